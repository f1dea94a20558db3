cmake_minimum_required(VERSION 3.18)
project(rotyre VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS ON)               # gnu11: keeps M_PI and POSIX prototypes
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # every static library ends up in librotyre_sti.so
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(ROTYRE_WERROR   "Treat build warnings as errors (on in CI)" OFF)
option(ROTYRE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROTYRE_TSAN     "Build with ThreadSanitizer (make tsan)" OFF)
option(ROTYRE_FUZZ     "Build the libFuzzer targets (needs clang)" OFF)
option(ROTYRE_TESTS    "Build the tests" ON)
option(ROTYRE_FORTRAN_TESTS "Build the Fortran STI host test (needs gfortran)" ON)

set(ROTYRE_WARNINGS -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wvla)
if(ROTYRE_WERROR)
  list(APPEND ROTYRE_WARNINGS -Werror)
endif()
add_compile_options("$<$<COMPILE_LANGUAGE:C>:${ROTYRE_WARNINGS}>")

if(ROTYRE_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ROTYRE_FUZZ needs clang: configure with -DCMAKE_C_COMPILER=clang")
  endif()
  # coverage for libFuzzer in every library the targets link; ASan/UBSan catch the bugs
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(ROTYRE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(ROTYRE_TSAN)
  if(ROTYRE_SANITIZE OR ROTYRE_FUZZ)
    message(FATAL_ERROR "ROTYRE_TSAN does not combine with ROTYRE_SANITIZE or ROTYRE_FUZZ (ASan)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# ---- dependencies (Debian 12 packages; see docs/architecture.md) ----
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS ida sunlinsolklu sunlinsolspgmr sunmatrixsparse nvecserial)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(FFTW3   REQUIRED IMPORTED_TARGET fftw3)
find_library(FFTW3_THREADS_LIB fftw3_threads REQUIRED)  # libfftw3-dev: the planner lock (base/libguard.c)
pkg_check_modules(MATIO   REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(ARPACK  REQUIRED IMPORTED_TARGET arpack)
pkg_check_modules(BLAS    REQUIRED IMPORTED_TARGET blas)
find_library(M_LIB m REQUIRED)
# CHOLMOD (libsuitesparse-dev): nested-dissection fill ordering for the sparse LU factorisations
find_library(CHOLMOD_LIB cholmod REQUIRED)
# UMFPACK (libsuitesparse-dev): multifrontal LU (transient, statics, Eulerian and linear models)
find_library(UMFPACK_LIB umfpack REQUIRED)

set(ROTYRE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/include)

# one library per folder; arrows: base <- roads <- core <- linear <- fast <- sti, cli
add_subdirectory(base)
add_subdirectory(roads)
add_subdirectory(core)
add_subdirectory(linear)
add_subdirectory(fast)
add_subdirectory(sti)
add_subdirectory(cli)
add_subdirectory(bench)

if(ROTYRE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
