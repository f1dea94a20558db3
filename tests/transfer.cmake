# Transfer functions (linear/transfer.c, issue 6): exact (sparse complex LU per frequency) against
# dense LAPACK, both solve sides, modal superposition with the static residual against exact.
rotyre_add_test(test_transfer SOURCES test_transfer.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base)
# the residual with fixed poles: the fit recovers its own form, errors, its time domain (a ramp)
rotyre_add_test(test_pole_residual SOURCES test_pole_residual.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base)
# the gas law in the linear model: the pressure state restores the gas spring (coarse tyre)
rotyre_add_test(test_gas_linear SOURCES test_gas_linear.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir)
