# The Eulerian description and the linear model of the rolling tyre (issue 6).
rotyre_add_test(test_spinning SOURCES test_spinning.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir --mesh coarse)
