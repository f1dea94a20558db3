# fast: the reduced shell with the nonlinear tread and contact (issue 24; docs/theory.md §19).
file(GLOB FAST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(rotyre_fast STATIC ${FAST_SOURCES})
target_include_directories(rotyre_fast PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# BLAS (libopenblas-dev: cblas.h and libblas): the dense reduced algebra
target_link_libraries(rotyre_fast PUBLIC rotyre_linear rotyre_core PkgConfig::LAPACKE PkgConfig::BLAS)
