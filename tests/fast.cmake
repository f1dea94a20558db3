# The fast model (issue 24, docs/theory.md §19).
# standing, against the shell: static stiffness and footprint, a ground pulse (the shell's
# transient on the same pulse, 0.25 s)
rotyre_add_test(test_fast_standing SOURCES test_fast_standing.c LIBS rotyre_fast rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir)
# rolling at 10 m/s: the steady state kept on the flat road, the 4 x 200 mm cleat against the
# shell's transient (bench/transient's event)
rotyre_add_test(test_fast_rolling SOURCES test_fast_rolling.c LIBS rotyre_fast rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir ${ROTYRE_SOURCE_DIR}/data/roads/cleat_4x200.rdf)
# the standing poster (pink noise, 2 s): the peaks of H1 against the shell's H1 of the
# validation run (docs/validation/compare-poster, make validation)
rotyre_add_test(test_fast_poster SOURCES test_fast_poster.c ${ROTYRE_SOURCE_DIR}/cli/poster_signal.c
                LIBS rotyre_fast rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir ${ROTYRE_SOURCE_DIR}/docs/validation/compare-poster/v0/h1.csv)
target_include_directories(test_fast_poster PRIVATE ${ROTYRE_SOURCE_DIR}/cli)
# camber 2 deg and toe 1 deg at 10 m/s against the shell's transient (validation: the shell runs
# 0.3 s twice, about 7 min)
rotyre_add_test(test_fast_slip SOURCES test_fast_slip.c LIBS rotyre_fast rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir)
set_tests_properties(test_fast_slip PROPERTIES LABELS validation)
# the public fast tyre and its stepper: the cache, the host's calls (rejected steps,
# differencing, off-grid times), two threads, rolling over the cleat with the road standing, the
# carrier's acceleration
rotyre_add_test(test_fast_stepper SOURCES test_fast_stepper.c LIBS rotyre_fast rotyre_linear rotyre_core rotyre_roads rotyre_base Threads::Threads
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir ${ROTYRE_SOURCE_DIR}/data/roads/cleat_4x200.rdf)
# rotyre cleat | poster --model fast: the cache in the output folder, MODEL = 'FAST', refusals
set(FAST_TMP ${CMAKE_CURRENT_BINARY_DIR}/fast-tmp)
file(MAKE_DIRECTORY ${FAST_TMP})
rotyre_add_test(test_cli_fast SOURCES test_cli_fast.c
                ARGS $<TARGET_FILE:rotyre> ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir ${FAST_TMP})
add_dependencies(test_cli_fast rotyre)
# rolling resistance at 20 m/s against the shell's transient (validation: the shell's 0.25 s)
rotyre_add_test(test_fast_rrc SOURCES test_fast_rrc.c LIBS rotyre_fast rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir)
set_tests_properties(test_fast_rrc PROPERTIES LABELS validation TIMEOUT 1800)
# the same on the coarse test tyre (seconds: what the sanitizer builds run)
add_test(NAME test_fast_stepper_coarse COMMAND test_fast_stepper ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir
         ${ROTYRE_SOURCE_DIR}/data/roads/cleat_4x200.rdf WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(test_fast_stepper_coarse PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}")
