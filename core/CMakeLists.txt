# core: the nonlinear shell tyre (parameters, mesh, forces, contact, rim, transient solver).
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(rotyre_core STATIC ${CORE_SOURCES})
target_include_directories(rotyre_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotyre_core PUBLIC rotyre_roads rotyre_base
  SUNDIALS::ida SUNDIALS::sunlinsolklu SUNDIALS::sunlinsolspgmr SUNDIALS::sunmatrixsparse SUNDIALS::nvecserial
  ${CHOLMOD_LIB} ${UMFPACK_LIB} ${M_LIB})
# LAPACKE: the neutral-surface bending stiffness of a laminate (laminate.c, dposv)
target_link_libraries(rotyre_core PUBLIC PkgConfig::LAPACKE)
