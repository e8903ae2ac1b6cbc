# oba::oba, the library as a program links it (docs/library.md): the objects
# of every layer in one static liboba.a, so that a user links one target (or
# pkg-config's -loba) and never meets the layers. The layers stay static
# libraries of their own for the project's command, tests and benchmarks,
# which link what they use; liboba.a takes their object files as they are,
# compiled once with the project's flags (-ffp-contract=off included).
#
# The command of src/cli is the target `oba`, so this one is oba_library:
# liboba.a in the build tree, oba::oba there (an alias) and once installed
# (cmake/oba_package.cmake exports it under that name).
include(GNUInstallDirs)

# Every layer of src/oba, in the order of docs/architecture.md.
set(OBA_LIBRARY_LAYERS geometry world collision qp scene io sim api)

# What the layers link besides one another, so what a program that links
# liboba.a must link too: a static library carries no dependencies of its
# own. Eigen is public (the headers use it); the rest is needed at link time
# only. cmake/obaConfig.cmake.in and cmake/oba.pc.in find the same list again,
# under the same target names.
pkg_check_modules(oba_clp REQUIRED IMPORTED_TARGET clp)
foreach(lib cholmod amd)
  string(TOUPPER ${lib} upper)
  add_library(oba_private::${lib} UNKNOWN IMPORTED)
  set_target_properties(oba_private::${lib} PROPERTIES IMPORTED_LOCATION "${${upper}_LIBRARY}")
endforeach()
find_package(TBB REQUIRED)  # also found by src/oba/sim, in its own scope
set(oba_library_dependencies
  Qhull::qhull_r PkgConfig::oba_clp oba_private::cholmod oba_private::amd TBB::tbb TinyGLTF::TinyGLTF Threads::Threads)

# A layer that starts to link something new must add it to the lists above
# (and to the installed package's); a new layer, to OBA_LIBRARY_LAYERS. Both
# are checked here rather than found out by a user's failing link.
set(oba_known_links oba_options Eigen3::Eigen nlohmann_json::nlohmann_json  # headers only, of the layers' sources
    Qhull::qhull_r PkgConfig::CLP "${CHOLMOD_LIBRARY}" "${AMD_LIBRARY}" TBB::tbb TinyGLTF::TinyGLTF Threads::Threads)
get_property(oba_layer_dirs DIRECTORY ${PROJECT_SOURCE_DIR}/src/oba PROPERTY SUBDIRECTORIES)
foreach(dir ${oba_layer_dirs})
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    string(REGEX REPLACE "^oba_" "" layer ${t})
    if(type STREQUAL "STATIC_LIBRARY" AND NOT layer IN_LIST OBA_LIBRARY_LAYERS)
      message(FATAL_ERROR "${t} (${dir}) is not in liboba.a: add it to OBA_LIBRARY_LAYERS in ${CMAKE_CURRENT_LIST_FILE}")
    endif()
  endforeach()
endforeach()
set(oba_library_objects "")
foreach(layer ${OBA_LIBRARY_LAYERS})
  list(APPEND oba_library_objects $<TARGET_OBJECTS:oba_${layer}>)
  get_target_property(links oba_${layer} LINK_LIBRARIES)
  if(NOT links)
    continue()
  endif()
  foreach(item ${links})
    string(REGEX REPLACE "^oba_" "" linked_layer "${item}")
    if(NOT item IN_LIST oba_known_links AND NOT linked_layer IN_LIST OBA_LIBRARY_LAYERS)
      message(FATAL_ERROR "oba_${layer} links ${item}, which liboba.a does not declare: add it to "
                          "oba_library_dependencies in ${CMAKE_CURRENT_LIST_FILE}, cmake/obaConfig.cmake.in and cmake/oba.pc.in")
    endif()
  endforeach()
endforeach()

add_library(oba_library STATIC ${oba_library_objects})
add_library(oba::oba ALIAS oba_library)
set_target_properties(oba_library PROPERTIES OUTPUT_NAME oba EXPORT_NAME oba LINKER_LANGUAGE CXX)
target_include_directories(oba_library PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>  # oba/api/version.h
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(oba_library PUBLIC cxx_std_20)
# The library's inline and template code (its headers, Eigen's) is compiled
# into the program too, and the linker keeps one copy: without fused
# multiply-adds there as in the library, so that a program's frames are the
# bits of `oba run`'s (docs/architecture.md: determinism).
target_compile_options(oba_library INTERFACE $<INSTALL_INTERFACE:-ffp-contract=off>)
target_link_libraries(oba_library PUBLIC Eigen3::Eigen PRIVATE ${oba_library_dependencies})
