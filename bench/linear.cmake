# The linear model end to end (steady state, linearisation, modes, G exact and modal, linsim), one core.
add_executable(bench_linear ${CMAKE_CURRENT_SOURCE_DIR}/linear.c)
set_target_properties(bench_linear PROPERTIES OUTPUT_NAME linear)
target_compile_definitions(bench_linear PRIVATE ROTYRE_DEFAULT_TYRE="${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir")
target_link_libraries(bench_linear PRIVATE rotyre_linear rotyre_core rotyre_roads rotyre_base ${M_LIB})
if(TARGET rotyre) # --campbell times the product's command (worker processes)
  target_compile_definitions(bench_linear PRIVATE ROTYRE_CLI="$<TARGET_FILE:rotyre>")
  add_dependencies(bench_linear rotyre)
endif()
