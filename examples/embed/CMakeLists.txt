# A program built against an installed oba (docs/library.md):
#
#   cmake -S examples/embed -B build/embed -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build/embed && build/embed/pile out/pile
#
# PREFIX is where oba is installed (`cmake --install build/release --prefix
# PREFIX`, or /usr for the Debian package, which needs no CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.25)
project(oba_embed LANGUAGES CXX)

find_package(oba 0.2 CONFIG REQUIRED)

add_executable(pile main.cpp)
target_link_libraries(pile PRIVATE oba::oba)  # headers, C++20, liboba.a and what it needs
