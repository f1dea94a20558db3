# Roads (issue 3): analytic shapes, .rdf/.rgd parsing and errors, ISO 8608 spectra and
# coherence, ground motion and world contact, drum, function roads (a host's road routine),
# Welch estimator, and the road CLI.
set(ROADS_TMP ${CMAKE_CURRENT_BINARY_DIR}/roads-tmp)
file(MAKE_DIRECTORY ${ROADS_TMP})
rotyre_add_test(test_welch SOURCES test_welch.c LIBS rotyre_base)
rotyre_add_test(test_h1 SOURCES test_h1.c LIBS rotyre_base)
rotyre_add_test(test_road_shapes SOURCES test_road_shapes.c LIBS rotyre_roads rotyre_base)
rotyre_add_test(test_road_iso8608 SOURCES test_road_iso8608.c LIBS rotyre_roads rotyre_base)
rotyre_add_test(test_road_ground SOURCES test_road_ground.c LIBS rotyre_roads rotyre_base)
rotyre_add_test(test_road_drum SOURCES test_road_drum.c LIBS rotyre_roads rotyre_base)
rotyre_add_test(test_road_function SOURCES test_road_function.c LIBS rotyre_roads rotyre_base)
rotyre_add_test(test_road_rdf SOURCES test_road_rdf.c LIBS rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR} ${ROADS_TMP})
rotyre_add_test(test_road_grid SOURCES test_road_grid.c LIBS rotyre_roads rotyre_base ARGS ${ROADS_TMP})

# End-to-end runs of `rotyre road ...` (when the CLI is part of this build).
if(TARGET rotyre)
  set(R $<TARGET_FILE:rotyre>)
  set(D ${ROTYRE_SOURCE_DIR}/data/roads)
  function(road_cli name regex)
    add_test(NAME ${name} COMMAND ${ARGN})
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}" ENVIRONMENT "${ROTYRE_TEST_ENV}")
  endfunction()
  # the paper's trapeze: 2 mm half way up the leading bevel, flat 4 mm top
  road_cli(test_road_cli_eval "^1\\.002 0 0\\.002 1 0 1\n1\\.1 0\\.5 0\\.004 0 0 1\n$"
           ${R} road eval ${D}/cleat_4x200.rdf --xy 1.002,0 --xy 1.1,0.5)
  road_cli(test_road_cli_info "\"type\": \"PLANK\".*\"height_m\": 0\\.004" ${R} road info ${D}/cleat_4x200.rdf --json)
  road_cli(test_road_cli_info_text "bevel_edge_length +0\\.004 m" ${R} road info ${D}/cleat_4x200.rdf)
  road_cli(test_road_cli_profile "wrote .*cleat\\.csv \\(401 points\\)"
           ${R} road profile ${D}/cleat_4x200.rdf --y 0 --x0 0.9 --x1 1.3 --dx 0.001 -o ${ROADS_TMP}/cleat.csv)
  road_cli(test_road_cli_help "usage: rotyre road profile" ${R} road profile --help)
  road_cli(test_road_cli_drum_time "^0 0 0\\.01 " ${R} road eval ${D}/drum.rdf --t 0.1772 --xy 0,0)
  if(EXISTS ${ROTYRE_SOURCE_DIR}/tests/data/opencrg/crg-txt/handmade_straight.crg)
    road_cli(test_road_cli_crg_uv "^[-0-9.e]+ [-0-9.e]+ [-0-9.e]+ 10 0\\.5 "
             ${R} road eval ${ROTYRE_SOURCE_DIR}/tests/data/opencrg/crg-txt/handmade_straight.crg --uv 10,0.5)
  endif()
  add_test(NAME test_road_cli_bad COMMAND ${R} road info ${ROTYRE_SOURCE_DIR}/tests/roads.cmake)
  set_tests_properties(test_road_cli_bad PROPERTIES WILL_FAIL TRUE)
endif()
