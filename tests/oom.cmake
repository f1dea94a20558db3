# Out of memory (issue 21): the failing allocator of tests/fail_alloc.c replaces malloc, calloc,
# realloc, free, strdup and strndup of the test and of rotyre's static libraries (GNU ld
# --wrap; shared libraries keep the real ones), and each test fails every allocation of a
# library call in turn. Under ROTYRE_SANITIZE, LeakSanitizer checks the shared libraries too.
set(ROTYRE_OOM_WRAP "-Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free,--wrap=strdup,--wrap=strndup")
function(rotyre_add_oom_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;ARGS" ${ARGN})
  rotyre_add_test(${name} SOURCES ${T_SOURCES} fail_alloc.c oom_sweep.c LIBS ${T_LIBS} ARGS ${T_ARGS})
  target_link_options(${name} PRIVATE ${ROTYRE_OOM_WRAP})
endfunction()

rotyre_add_oom_test(test_oom_tir SOURCES test_oom_tir.c LIBS rotyre_core rotyre_roads rotyre_base ARGS ${ROTYRE_SOURCE_DIR})
rotyre_add_oom_test(test_oom_build SOURCES test_oom_build.c LIBS rotyre_core rotyre_roads rotyre_base
                    ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir)
# every allocation, and the public entry points (minutes; under ASan: ctest -R oom in that build)
add_test(NAME test_oom_build_every COMMAND test_oom_build ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir --every
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(test_oom_build_every PROPERTIES LABELS validation TIMEOUT 7200 ENVIRONMENT "${ROTYRE_TEST_ENV}")
# the reduced solver's kept failure (its LU out of memory) in the transient's message
rotyre_add_oom_test(test_reduced_failure SOURCES test_reduced_failure.c LIBS rotyre_core rotyre_roads rotyre_base
                    ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir)
# the linearisation from the coarse tyre's steady rolling at 10 m/s (solved once, outside the count)
rotyre_add_oom_test(test_oom_linearise SOURCES test_oom_linearise.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                    ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir 10)
set_tests_properties(test_oom_linearise PROPERTIES TIMEOUT 900)
add_test(NAME test_oom_linearise_every COMMAND test_oom_linearise ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir 10 --every
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(test_oom_linearise_every PROPERTIES LABELS validation TIMEOUT 10800 ENVIRONMENT "${ROTYRE_TEST_ENV}")
