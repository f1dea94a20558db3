# Ring test (issue 6): the Eulerian gyroscopic terms against the analytic rotating ring.
rotyre_add_test(test_ring SOURCES test_ring.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base PkgConfig::LAPACKE)
