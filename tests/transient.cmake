# The transient's set-up and failure reports (issue 21): unknown ROTYRE_LINEAR_SOLVER, refused
# IDASet* calls; coarse test tyre, seconds.
rotyre_add_test(test_transient_errors SOURCES test_transient_errors.c LIBS rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir)
