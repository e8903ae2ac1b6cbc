# libFuzzer targets for the input parsers. A separate project, because
# libFuzzer needs Clang and instruments every library it reaches:
#   cmake -S fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build/fuzz && fuzz/run.sh build/fuzz 60
# It builds the project's own geometry, collision, world and scene layers from their
# CMakeLists.txt, with this project's flags.
cmake_minimum_required(VERSION 3.25)
project(oba_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need Clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Qhull REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

get_filename_component(OBA_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

# Stands in for the main project's oba_options: coverage instrumentation
# for libFuzzer, and AddressSanitizer + UBSan so that memory errors and
# undefined behaviour are crashes the fuzzer finds.
add_library(oba_options INTERFACE)
target_include_directories(oba_options INTERFACE ${OBA_ROOT}/src)
target_compile_options(oba_options INTERFACE
  -ffp-contract=off -fno-omit-frame-pointer
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
target_link_options(oba_options INTERFACE -fsanitize=address,undefined)
target_link_libraries(oba_options INTERFACE Eigen3::Eigen)

foreach(layer geometry collision world scene)
  add_subdirectory(${OBA_ROOT}/src/oba/${layer} ${CMAKE_CURRENT_BINARY_DIR}/${layer})
endforeach()

add_executable(scene_fuzzer scene_fuzzer.cpp)
target_link_libraries(scene_fuzzer PRIVATE oba_scene oba_options)
target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
target_compile_definitions(scene_fuzzer PRIVATE OBA_FUZZ_DATA_DIR="${OBA_ROOT}/tests/scene/data")
