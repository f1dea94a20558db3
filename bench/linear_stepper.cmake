# The STI's linear mode against the shell tyre's stepping: wall seconds per simulated second.
add_executable(bench_linear_stepper ${CMAKE_CURRENT_SOURCE_DIR}/linear_stepper.c)
set_target_properties(bench_linear_stepper PROPERTIES OUTPUT_NAME linear_stepper)
target_compile_definitions(bench_linear_stepper PRIVATE ROTYRE_DEFAULT_TYRE="${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir")
target_link_libraries(bench_linear_stepper PRIVATE rotyre_linear rotyre_core rotyre_roads rotyre_base ${M_LIB})
