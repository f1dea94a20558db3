# Transfer functions (linear/transfer.c): exact G per frequency and modal G on a synthetic
# sparse model with 20 000 states (one core).
add_executable(bench_linear_tf ${CMAKE_CURRENT_SOURCE_DIR}/linear_tf.c)
set_target_properties(bench_linear_tf PROPERTIES OUTPUT_NAME linear_tf)
target_link_libraries(bench_linear_tf PRIVATE rotyre_linear rotyre_core rotyre_roads rotyre_base ${M_LIB})
