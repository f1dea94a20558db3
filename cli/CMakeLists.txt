# cli: the rotyre command-line tool, a thin shell over the C API.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_executable(rotyre ${CLI_SOURCES})
target_compile_definitions(rotyre PRIVATE ROTYRE_DEFAULT_TYRE="${ROTYRE_SOURCE_DIR}/data/tyres/205_55R16.tir")
target_link_libraries(rotyre PRIVATE rotyre_fast rotyre_linear rotyre_core rotyre_roads rotyre_base PkgConfig::FFTW3 ${M_LIB})
