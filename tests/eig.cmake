# Sparse eigenvalues in a band (linear/eig_band.c): the rolling tyre's modes (issue 6).
rotyre_add_test(test_eig_band SOURCES test_eig_band.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base)
