# Transfer functions (linear/transfer.c, issue 6): exact (sparse complex LU per frequency) against
# dense LAPACK, both solve sides, modal superposition with the static residual against exact.
rotyre_add_test(test_transfer SOURCES test_transfer.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base)
