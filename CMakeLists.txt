cmake_minimum_required(VERSION 3.25)
project(oba VERSION 0.2.0 LANGUAGES CXX)

# Release unless told otherwise: the simulator is only useful fast.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OBA_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(OBA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OBA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OBA_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(OBA_BUILD_PYTHON "Build the Python package (python/, docs/python.md)" ON)
# A sanitized extension module cannot be loaded into a plain interpreter, so
# a sanitizer build leaves the package out (without changing the option, so
# that the same build folder configured without sanitizers builds it again).
set(oba_python OFF)
if(OBA_BUILD_PYTHON AND OBA_SANITIZE)
  message(STATUS "OBA_SANITIZE: the Python package is not built")
elseif(OBA_BUILD_PYTHON)
  set(oba_python ON)
endif()
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the package is built for and tested with")
set(OBA_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared/ folder with the paper and the Maros-Meszaros QP set; tests that need it skip when it is absent")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Qhull REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
# AMD, for its amd_2 on storage of our own (qp/amd_ordering.h).
find_library(AMD_LIBRARY amd REQUIRED)
find_package(Threads REQUIRED)

# Position-independent code always: the libraries go into the Python
# extension module, a shared object, and liboba.a into programs that
# Debian's compiler links as position-independent executables by default.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Flags shared by every target of the project.
add_library(oba_options INTERFACE)
target_include_directories(oba_options INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(oba_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  # Determinism: no fused multiply-add contraction, so that the same scene gives
  # bit-identical results whatever the optimiser decides to fuse.
  -ffp-contract=off
  $<$<BOOL:${OBA_WERROR}>:-Werror>)
target_link_libraries(oba_options INTERFACE Eigen3::Eigen)
if(OBA_SANITIZE)
  target_compile_options(oba_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(oba_options INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(src/oba)
# The library as a program links it: one static liboba.a of every layer, the
# target oba::oba (cmake/oba_library.cmake).
include(cmake/oba_library.cmake)
add_subdirectory(src/cli)
add_subdirectory(blender)  # the Blender add-on's zip

if(OBA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(OBA_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(oba_python)
  add_subdirectory(python)
endif()

# `cmake --install` of the library (headers, liboba.a, the CMake package and
# oba.pc) and `cpack -G DEB` (cmake/oba_package.cmake); after every
# subdirectory, so that the package holds all of their install rules.
include(cmake/oba_package.cmake)
