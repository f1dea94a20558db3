# Issue 21 (hardening), the command line and the file readers: write failures, reruns into a used
# folder, interrupts, option bounds, FIFOs, what a file's text can hold, JSON escaping.
if(TARGET rotyre)
  set(HARDENING_TMP ${CMAKE_CURRENT_BINARY_DIR}/hardening-tmp)
  add_executable(test_hardening_cli test_hardening_cli.c)
  target_include_directories(test_hardening_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  foreach(c write_full out_not_dir failed_rerun interrupted option_bounds fifo file_text json_escape)
    add_test(NAME hardening_cli_${c} COMMAND test_hardening_cli ${c} $<TARGET_FILE:rotyre> ${ROTYRE_SOURCE_DIR}
             ${HARDENING_TMP}/${c})
    set_tests_properties(hardening_cli_${c} PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}" TIMEOUT 600)
  endforeach()
endif()
set(HARDENING_PARSER_TMP ${CMAKE_CURRENT_BINARY_DIR}/hardening-tmp/parsers)
add_executable(test_hardening_parsers test_hardening_parsers.c)
target_include_directories(test_hardening_parsers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_hardening_parsers PRIVATE rotyre_core rotyre_roads rotyre_base ${M_LIB})
foreach(c crg_cut numbers line_ends control fifo)
  add_test(NAME hardening_parsers_${c} COMMAND test_hardening_parsers ${c} ${ROTYRE_TEST_DATA}/opencrg
           ${HARDENING_PARSER_TMP})
  set_tests_properties(hardening_parsers_${c} PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}" TIMEOUT 120)
endforeach()
