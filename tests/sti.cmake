# STI plugin (sti/, librotyre_sti.so): hosts in C (dlopen) and Fortran 77 drive TYR501.
# Coarse test tyre data/tyres/test_coarse.tir: interface tests, not converged.
set(STI_TMP ${CMAKE_CURRENT_BINARY_DIR}/sti-tmp)
file(MAKE_DIRECTORY ${STI_TMP})
# the C host: one program, one ctest per part (compare, difference, multi, threads, errors,
# poster, poster_rig, host_road, hardening)
find_package(Threads REQUIRED)
rotyre_add_test(test_sti_host SOURCES test_sti_host.c sti_host_abi.c LIBS rotyre_core rotyre_roads rotyre_base ${CMAKE_DL_LIBS} Threads::Threads
                ARGS compare $<TARGET_FILE:rotyre_sti> ${ROTYRE_SOURCE_DIR} ${STI_TMP})
add_dependencies(test_sti_host rotyre_sti)
if(ROTYRE_STI_LEN_AFTER_EACH)
  target_compile_definitions(test_sti_host PRIVATE ROTYRE_STI_LEN_AFTER_EACH)
endif()
foreach(part difference multi threads errors poster poster_rig host_road hardening)
  add_test(NAME test_sti_${part} COMMAND test_sti_host ${part} $<TARGET_FILE:rotyre_sti> ${ROTYRE_SOURCE_DIR} ${STI_TMP}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(test_sti_${part} PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}")
endforeach()
# linear mode (ISWTCH 1x2 / MODEL = 'LINEAR'): against the library's linear simulation and SHELL mode
rotyre_add_test(test_sti_linear SOURCES test_sti_linear.c sti_host_abi.c
                LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base ${CMAKE_DL_LIBS}
                ARGS $<TARGET_FILE:rotyre_sti> ${ROTYRE_SOURCE_DIR} ${STI_TMP} $<TARGET_FILE:rotyre>)
add_dependencies(test_sti_linear rotyre_sti rotyre)
# the same on the shipped tyre, with the dynamic part of Fz too (hours: make validation)
add_test(NAME test_sti_linear_shipped
         COMMAND test_sti_linear $<TARGET_FILE:rotyre_sti> ${ROTYRE_SOURCE_DIR} ${STI_TMP} $<TARGET_FILE:rotyre>
                 ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir dynamic
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(test_sti_linear_shipped PROPERTIES LABELS validation TIMEOUT 10800 ENVIRONMENT "${ROTYRE_TEST_ENV}")
if(ROTYRE_STI_LEN_AFTER_EACH)
  target_compile_definitions(test_sti_linear PRIVATE ROTYRE_STI_LEN_AFTER_EACH)
endif()
# the Fortran 77 host (gfortran: lengths after the last argument), linked against the plugin,
# with a C reference run
if(ROTYRE_FORTRAN_TESTS AND NOT ROTYRE_STI_LEN_AFTER_EACH)
  include(CheckLanguage)
  check_language(Fortran)
  if(CMAKE_Fortran_COMPILER)
    enable_language(Fortran)
    rotyre_add_test(test_sti_f77 SOURCES test_sti_f77.f test_sti_f77_ref.c
                    LIBS rotyre_sti rotyre_core rotyre_roads rotyre_base
                    ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir ${ROTYRE_SOURCE_DIR}/data/roads/cleat_4x200.rdf)
    set_target_properties(test_sti_f77 PROPERTIES LINKER_LANGUAGE Fortran)
  else()
    message(STATUS "no Fortran compiler: test_sti_f77 is not built")
  endif()
endif()
# several tyres on several host threads (tests/test_sti_stress.c): 4 threads x 4 tyres, each
# cycle init / start / steps / end, bit-identical to the sequential run (FFTW's planner, METIS's
# rand(), ARPACK's SAVE state, strtok); the host's random() sequence untouched by a tyre start.
# In CI a few cycles; `make stress` runs issue 21's 40 cycles, 20 runs in a row (label stress).
rotyre_add_test(test_sti_stress_iso SOURCES test_sti_stress.c sti_host_abi.c
                LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base ${CMAKE_DL_LIBS} Threads::Threads
                ARGS $<TARGET_FILE:rotyre_sti> ${ROTYRE_SOURCE_DIR} ${STI_TMP} iso 6 1)
add_dependencies(test_sti_stress_iso rotyre_sti)
if(ROTYRE_STI_LEN_AFTER_EACH)
  target_compile_definitions(test_sti_stress_iso PRIVATE ROTYRE_STI_LEN_AFTER_EACH)
endif()
function(rotyre_sti_stress name)
  add_test(NAME ${name} COMMAND test_sti_stress_iso $<TARGET_FILE:rotyre_sti> ${ROTYRE_SOURCE_DIR} ${STI_TMP} ${ARGN}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}")
endfunction()
rotyre_sti_stress(test_sti_stress_modal modal 3 1)
rotyre_sti_stress(test_sti_stress_random random)
rotyre_sti_stress(test_sti_stress_iso_full iso 40 20)
rotyre_sti_stress(test_sti_stress_modal_full modal 40 20)
set_tests_properties(test_sti_stress_iso_full test_sti_stress_modal_full PROPERTIES LABELS stress TIMEOUT 43200)
# fast mode (ISWTCH 0x0 with MODEL = 'FAST', or tens digit 3): against the library's fast
# stepper bit for bit, with differencing calls, rejected steps and two tyres
rotyre_add_test(test_sti_fast SOURCES test_sti_fast.c sti_host_abi.c
                LIBS rotyre_fast rotyre_linear rotyre_core rotyre_roads rotyre_base ${CMAKE_DL_LIBS}
                ARGS $<TARGET_FILE:rotyre_sti> ${ROTYRE_SOURCE_DIR} ${STI_TMP})
add_dependencies(test_sti_fast rotyre_sti)
if(ROTYRE_STI_LEN_AFTER_EACH)
  target_compile_definitions(test_sti_fast PRIVATE ROTYRE_STI_LEN_AFTER_EACH)
endif()
# the same on the shipped tyre (two rolling builds, about 3 min: make validation)
add_test(NAME test_sti_fast_shipped
         COMMAND test_sti_fast $<TARGET_FILE:rotyre_sti> ${ROTYRE_SOURCE_DIR} ${STI_TMP} ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(test_sti_fast_shipped PROPERTIES LABELS validation TIMEOUT 1800 ENVIRONMENT "${ROTYRE_TEST_ENV}")
