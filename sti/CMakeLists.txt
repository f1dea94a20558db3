# librotyre_sti.so: the STI tyre subroutine (TYR501) for MBS hosts; docs/sti.md.
# Everything rotyre needs is linked in; the library exports only the STI entries
# (sources built with hidden visibility, symbols of the static rotyre libraries excluded).
option(ROTYRE_STI_LEN_AFTER_EACH
       "STI entry takes each CHARACTER length right after its string (Intel/CVF mixed_str_len_arg) instead of after the last argument" OFF)
find_package(Threads REQUIRED)
file(GLOB STI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(rotyre_sti SHARED ${STI_SOURCES})
set_target_properties(rotyre_sti PROPERTIES C_VISIBILITY_PRESET hidden)
if(ROTYRE_STI_LEN_AFTER_EACH)
  target_compile_definitions(rotyre_sti PRIVATE ROTYRE_STI_LEN_AFTER_EACH)
endif()
target_link_libraries(rotyre_sti PRIVATE rotyre_fast rotyre_linear rotyre_core rotyre_roads rotyre_base Threads::Threads ${M_LIB})
target_link_options(rotyre_sti PRIVATE -Wl,--exclude-libs,ALL)
if(NOT ROTYRE_SANITIZE AND NOT ROTYRE_FUZZ AND NOT ROTYRE_TSAN)
  target_link_options(rotyre_sti PRIVATE -Wl,--no-undefined)
endif()
