# The poster transfer function from the linear model (G) against the nonlinear transient (H1): wall times.
add_executable(bench_nvh ${CMAKE_CURRENT_SOURCE_DIR}/nvh.c ${ROTYRE_SOURCE_DIR}/cli/poster_signal.c)
set_target_properties(bench_nvh PROPERTIES OUTPUT_NAME nvh)
target_include_directories(bench_nvh PRIVATE ${ROTYRE_SOURCE_DIR}/cli)
target_compile_definitions(bench_nvh PRIVATE ROTYRE_DEFAULT_TYRE="${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir")
target_link_libraries(bench_nvh PRIVATE rotyre_linear rotyre_core rotyre_roads rotyre_base PkgConfig::FFTW3 ${M_LIB})
