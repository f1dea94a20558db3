# Transient speed: cleat at 10 m/s and pink-noise poster at 10 kHz output (default mesh), the shell and the fast model.
add_executable(bench_transient ${CMAKE_CURRENT_SOURCE_DIR}/transient.c ${ROTYRE_SOURCE_DIR}/cli/poster_signal.c)
target_include_directories(bench_transient PRIVATE ${ROTYRE_SOURCE_DIR}/cli)
set_target_properties(bench_transient PROPERTIES OUTPUT_NAME transient)
target_link_libraries(bench_transient PRIVATE rotyre_fast rotyre_linear rotyre_core rotyre_roads rotyre_base PkgConfig::FFTW3 ${M_LIB})
target_compile_definitions(bench_transient PRIVATE ROTYRE_SOURCE_DIR="${ROTYRE_SOURCE_DIR}")
