# The Eulerian description and the linear model of the rolling tyre (issue 6).
rotyre_add_test(test_spinning SOURCES test_spinning.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir --mesh coarse)
set_tests_properties(test_spinning PROPERTIES TIMEOUT 600)
# the shipped mesh: converged figures (geometric mean of the branches), `make validation`
add_test(NAME test_spinning_shipped COMMAND test_spinning ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir --mesh shipped
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(test_spinning_shipped PROPERTIES LABELS validation TIMEOUT 3600 ENVIRONMENT "${ROTYRE_TEST_ENV}")
# `rotyre modes` on the coarse test tyre: the R2 branches in the table
if(TARGET rotyre)
  add_test(NAME test_cli_modes COMMAND rotyre modes --tyre ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir --unloaded
           --spin 100 --fmax 250 --shapes 4 --out ${CMAKE_CURRENT_BINARY_DIR}/modes-out)
  set_tests_properties(test_cli_modes PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}"
                       PASS_REGULAR_EXPRESSION "steady residual [0-9.e-]+;.*R2 backward.*R2 forward.*mode shapes: .*shapes.mat")
endif()
# steady free rolling (continuation from the static preload) and the loaded modes, coarse mesh
rotyre_add_test(test_steady_rolling SOURCES test_steady_rolling.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir)
set_tests_properties(test_steady_rolling PROPERTIES TIMEOUT 900)
# `rotyre campbell` on the coarse test tyre: a speed list (each from the preload), fore-aft and vertical named
if(TARGET rotyre)
  add_test(NAME test_cli_campbell COMMAND rotyre campbell --tyre ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir
           --load 4000 --speeds 0,10 --out ${CMAKE_CURRENT_BINARY_DIR}/campbell-out)
  set_tests_properties(test_cli_campbell PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}" TIMEOUT 600
                       PASS_REGULAR_EXPRESSION " 0.0 m/s.*fore-aft [0-9.]+ Hz.*vertical [0-9.]+ Hz.*10.0 m/s.*fore-aft")
  # --jobs: 2 worker processes and one give the same campbell.csv, byte for byte
  add_test(NAME test_cli_campbell_jobs1 COMMAND rotyre campbell --tyre ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir
           --load 4000 --speeds 0,10,20 --jobs 1 --out ${CMAKE_CURRENT_BINARY_DIR}/campbell-j1)
  add_test(NAME test_cli_campbell_jobs2 COMMAND rotyre campbell --tyre ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir
           --load 4000 --speeds 0,10,20 --jobs 2 --out ${CMAKE_CURRENT_BINARY_DIR}/campbell-j2)
  add_test(NAME test_cli_campbell_jobs_same COMMAND ${CMAKE_COMMAND} -E compare_files
           ${CMAKE_CURRENT_BINARY_DIR}/campbell-j1/campbell.csv ${CMAKE_CURRENT_BINARY_DIR}/campbell-j2/campbell.csv)
  set_tests_properties(test_cli_campbell_jobs1 test_cli_campbell_jobs2 PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}" TIMEOUT 600)
  set_tests_properties(test_cli_campbell_jobs_same PROPERTIES DEPENDS "test_cli_campbell_jobs1;test_cli_campbell_jobs2")
  # the shipped tyre at rest in the default band (5-130 Hz): the band search's residual check holds
  # at the edges of its disks (ARPACK tol 1e-10 left 1.1e-6 there and failed, theory §16); the
  # fore-aft and vertical modes are found and named
  add_test(NAME test_cli_campbell_shipped_rest COMMAND rotyre campbell --load 4000 --speeds 0 --jobs 1
           --out ${CMAKE_CURRENT_BINARY_DIR}/campbell-shipped-rest)
  set_tests_properties(test_cli_campbell_shipped_rest PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}" TIMEOUT 600
                       PASS_REGULAR_EXPRESSION " 0.0 m/s.*fore-aft [0-9.]+ Hz.*vertical [0-9.]+ Hz")
endif()
# rotyre_campbell_run on 1, 2 and 3 worker threads: the same table to the last bit (coarse test tyre)
rotyre_add_test(test_campbell_jobs SOURCES test_campbell_jobs.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir)
set_tests_properties(test_campbell_jobs PROPERTIES TIMEOUT 900)
# the linear model A, B, Bp, C, D, Dp: step check, flat-road invariants, exact vs modal G (coarse mesh)
rotyre_add_test(test_linearise SOURCES test_linearise.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir)
set_tests_properties(test_linearise PROPERTIES TIMEOUT 900)
# `rotyre linearise` (with the step check) and `rotyre tf` from its model.mat, coarse test tyre at 20 m/s
if(TARGET rotyre)
  add_test(NAME test_cli_linearise COMMAND rotyre linearise --tyre ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir
           --load 4000 --speed 20 --patch 5x3 --check --out ${CMAKE_CURRENT_BINARY_DIR}/linearise-out)
  set_tests_properties(test_cli_linearise PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}" TIMEOUT 600
                       PASS_REGULAR_EXPRESSION "2161 states, 27 inputs, 6 outputs.*step check.*A [0-9.]+e-0[6-9]")
  add_test(NAME test_cli_tf COMMAND rotyre tf --model ${CMAKE_CURRENT_BINARY_DIR}/linearise-out/model.mat
           --method both --fmin 0 --fmax 250 --nf 26 --out ${CMAKE_CURRENT_BINARY_DIR}/tf-out)
  set_tests_properties(test_cli_tf PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}" TIMEOUT 600 DEPENDS test_cli_linearise
                       PASS_REGULAR_EXPRESSION "largest modal-exact difference [0-9.]+e-0[3-9] of the peak")
endif()
# linear vs nonlinear on the poster: 0.1 mm at 20-200 Hz, standing and 20 m/s (coarse mesh);
# `make validation` (it does not hold yet: theory §17.5)
rotyre_add_test(test_poster_linear SOURCES test_poster_linear.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir --mesh coarse)
set_tests_properties(test_poster_linear PROPERTIES TIMEOUT 1800 LABELS validation)
# the same on the shipped mesh, rolling at 20 m/s (the coarse mesh's 24-node polygon does not roll
# like the Eulerian fixed point; about an hour)
add_test(NAME test_poster_linear_shipped COMMAND test_poster_linear ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir
         --mesh shipped --speeds 20 --freqs 20,60,100,200)
set_tests_properties(test_poster_linear_shipped PROPERTIES LABELS validation TIMEOUT 10800 ENVIRONMENT "${ROTYRE_TEST_ENV}")
# `rotyre linsim` from the model.mat of test_cli_linearise: implicit, 50 ms of pink noise at 10 kHz
if(TARGET rotyre)
  add_test(NAME test_cli_linsim COMMAND rotyre linsim --model ${CMAKE_CURRENT_BINARY_DIR}/linearise-out/model.mat
           --duration 0.05 --out ${CMAKE_CURRENT_BINARY_DIR}/linsim-out)
  set_tests_properties(test_cli_linsim PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}" TIMEOUT 600 DEPENDS test_cli_linearise
                       PASS_REGULAR_EXPRESSION "501 samples at 10000 Hz \\(implicit\\): rms Fx [0-9.e+]+ N, Fz [0-9.e+]+ N")
endif()
# `rotyre linsim --road`: the patch inputs of that model from a road file (1 mm sine from x = 2 m)
if(TARGET rotyre)
  add_test(NAME test_cli_linsim_road COMMAND rotyre linsim --model ${CMAKE_CURRENT_BINARY_DIR}/linearise-out/model.mat
           --road ${ROTYRE_SOURCE_DIR}/data/roads/sine.rdf --x0 1.9 --duration 0.05 --out ${CMAKE_CURRENT_BINARY_DIR}/linsim-road-out)
  set_tests_properties(test_cli_linsim_road PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}" TIMEOUT 600 DEPENDS test_cli_linearise
                       PASS_REGULAR_EXPRESSION "linear response to road_z_centre, 500 samples at 10000 Hz \\(implicit\\): rms Fx [0-9.e+]+ N, Fz [1-9][0-9.e+]* N")
endif()
# the two paths to steady rolling (direct continuation; transient roll mapped to the slots) agree
rotyre_add_test(test_steady_paths SOURCES test_steady_paths.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir)
set_tests_properties(test_steady_paths PROPERTIES TIMEOUT 900)
# the public linear-model handle: model.mat round trip, implicit vs modal linear simulation, errors
rotyre_add_test(test_linear_api SOURCES test_linear_api.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(test_linear_api PROPERTIES TIMEOUT 900)
# `rotyre steady --path transient` (free roll mapped into the slots, then Newton), coarse test tyre
if(TARGET rotyre)
  add_test(NAME test_cli_steady_transient COMMAND rotyre steady --tyre ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir
           --load 4000 --speed 20 --path transient --out ${CMAKE_CURRENT_BINARY_DIR}/steady-transient-out)
  set_tests_properties(test_cli_steady_transient PROPERTIES ENVIRONMENT "${ROTYRE_TEST_ENV}" TIMEOUT 600
                       PASS_REGULAR_EXPRESSION "residual [0-9.]+e-(09|1[0-9]), spin 64.4[0-9]* rad/s")
endif()
# the grid phase (theory §18.3): the grid turned, the steady state moved to it, the bank of phases
rotyre_add_test(test_grid_phase SOURCES test_grid_phase.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(test_grid_phase PROPERTIES TIMEOUT 900)
# the shipped tyre's bank converges in the number of phases (K 1, 4, 8 at 20 m/s; 30 min)
add_test(NAME test_grid_phase_shipped COMMAND test_grid_phase ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir
         ${CMAKE_CURRENT_BINARY_DIR} --convergence)
set_tests_properties(test_grid_phase_shipped PROPERTIES LABELS validation TIMEOUT 7200 ENVIRONMENT "${ROTYRE_TEST_ENV}")
# the LU with the velocities eliminated against the full LU (random, coarse steady Jacobian, state matrix)
rotyre_add_test(test_kinematic_lu SOURCES test_kinematic_lu.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir)
set_tests_properties(test_kinematic_lu PROPERTIES TIMEOUT 600)
# the steady state, the modes and G against the reference of the full-LU, secant code (issue 22)
rotyre_add_test(test_linear_reference SOURCES test_linear_reference.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir ${ROTYRE_TEST_DATA}/linear_coarse_ref.txt)
set_tests_properties(test_linear_reference PROPERTIES TIMEOUT 600)
# the rubber's Maxwell branches in steady rolling on the shipped mesh: a speed-flat rolling resistance
rotyre_add_test(test_rubber_rolling SOURCES test_rubber_rolling.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir)
set_tests_properties(test_rubber_rolling PROPERTIES TIMEOUT 900)
# the loaded modes with the rubber's Maxwell branches: the same structural modes listed (coarse tyre)
rotyre_add_test(test_rubber_modes SOURCES test_rubber_modes.c LIBS rotyre_linear rotyre_core rotyre_roads rotyre_base
                ARGS ${ROTYRE_SOURCE_DIR}/data/tyres/test_coarse.tir)
