# linear: modes, steady state, Eulerian linearisation, transfer functions (issues 4, 6).
file(GLOB LINEAR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(rotyre_linear STATIC ${LINEAR_SOURCES})
target_include_directories(rotyre_linear PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotyre_linear PUBLIC rotyre_core PkgConfig::ARPACK PkgConfig::MATIO ${UMFPACK_LIB})
# LAPACKE: the dense eigenvalue fallback of eig_band.c (dgeev)
target_link_libraries(rotyre_linear PUBLIC PkgConfig::LAPACKE)
