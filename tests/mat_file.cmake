# linear/mat_file (issue 6): .mat writer and reader through matio, round trips and failures;
# scratch files go to the build tree.
rotyre_add_test(test_mat_file SOURCES test_mat_file.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${CMAKE_CURRENT_BINARY_DIR})
