# What `cmake --install` adds for programs that use the library, beside the
# command, the viewer, the scenes, the Python package and the Blender add-on
# of the subdirectories: liboba.a, the public headers, the CMake package
# (find_package(oba CONFIG), target oba::oba) and pkg-config's oba.pc. Every
# path in them is relative to the prefix, so an installed tree works wherever
# it is moved (a tarball unpacked elsewhere, a `dpkg-deb -x` root).
# Then CPack: `cd build/release && cpack -G DEB` packs all of it for /usr.
# scripts/package_test.sh checks both.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(OBA_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/oba)

# The public headers: oba/oba.h and every header of src/oba that it includes,
# directly or not, found by reading their #include lines (oba/api/version.h
# is generated). scripts/package_test.sh compiles oba/oba.h against the
# installed headers alone, which shows that the set is complete.
set(oba_public_headers "")
set(oba_pending oba/oba.h)
while(oba_pending)
  list(POP_FRONT oba_pending header)
  if(header IN_LIST oba_public_headers)
    continue()
  endif()
  list(APPEND oba_public_headers ${header})
  if(header STREQUAL "oba/api/version.h")
    set(file ${PROJECT_BINARY_DIR}/generated/${header})
  else()
    set(file ${PROJECT_SOURCE_DIR}/src/${header})
    # Read again when a header changes, so that a new include is installed.
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  endif()
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "public header ${header} (included by oba/oba.h) not found: ${file}")
  endif()
  file(STRINGS ${file} includes REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]oba/")
  foreach(line ${includes})
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"](oba/[^>\"]+)[>\"].*$" "\\1" included "${line}")
    list(APPEND oba_pending ${included})
  endforeach()
endwhile()
foreach(header ${oba_public_headers})
  get_filename_component(dir ${header} DIRECTORY)
  if(header STREQUAL "oba/api/version.h")
    install(FILES ${PROJECT_BINARY_DIR}/generated/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir})
  else()
    install(FILES ${PROJECT_SOURCE_DIR}/src/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir})
  endif()
endforeach()
list(LENGTH oba_public_headers count)
message(STATUS "oba: ${count} public headers to install (oba/oba.h and what it includes)")

# liboba.a and the CMake package.
install(TARGETS oba_library EXPORT obaTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT obaTargets NAMESPACE oba:: DESTINATION ${OBA_INSTALL_CMAKEDIR} FILE obaTargets.cmake)
configure_package_config_file(cmake/obaConfig.cmake.in ${PROJECT_BINARY_DIR}/package/obaConfig.cmake
                              INSTALL_DESTINATION ${OBA_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/obaConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/obaConfig.cmake ${PROJECT_BINARY_DIR}/package/obaConfigVersion.cmake
        DESTINATION ${OBA_INSTALL_CMAKEDIR})

# oba.pc, whose prefix is found from the file's own folder (${pcfiledir}).
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  message(FATAL_ERROR "CMAKE_INSTALL_LIBDIR and CMAKE_INSTALL_INCLUDEDIR must be relative to the prefix (oba.pc and the CMake package are relocatable)")
endif()
file(RELATIVE_PATH OBA_PC_PREFIX_FROM_PCFILEDIR /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" OBA_PC_PREFIX_FROM_PCFILEDIR "${OBA_PC_PREFIX_FROM_PCFILEDIR}")
configure_file(cmake/oba.pc.in ${PROJECT_BINARY_DIR}/package/oba.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/package/oba.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The Debian package: everything above, for the prefix /usr.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME oba)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "oba maintainers <oba-maintainers@invalid>" CACHE STRING
    "The Maintainer field of the Debian package")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "optimization-based animation of rigid bodies")
set(CPACK_PACKAGE_DESCRIPTION
    "Simulates crowded scenes of rigid bodies (piles, stacks, jams, rubble) by the method of
Milenkovic and Schmidl, Optimization-Based Animation (SIGGRAPH 2001): the oba
command (JSON scene to glTF animation, trajectory and statistics) with its web
viewer and the paper's scenes; the C++ library (static liboba.a, headers, CMake
package oba::oba, pkg-config oba); the Python package oba; the Blender add-on's
zip in /usr/share/oba.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # oba_0.2.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The shared libraries that the command and the Python module load (libc6,
# libstdc++6, Qhull, Clp, CHOLMOD, AMD, oneTBB, tinygltf), with their
# versions, by dpkg-shlibdeps.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# What the library's users need to compile and link against liboba.a (see
# obaConfig.cmake.in and oba.pc.in): Eigen for the headers; the -dev packages
# of the private dependencies for their CMake packages, .pc files and .so
# links; pkg-config, which both find Clp with. And the Python package's own:
# the Python its module is built for, and NumPy.
set(oba_python_depends "")
set(oba_python_recommends "")
set(oba_python_suggests "")
if(oba_python)
  set(oba_python_recommends ", python3-tqdm")
  set(oba_python_suggests ", python3-distributed")
  find_package(Python3 REQUIRED COMPONENTS Interpreter)  # python/ found it in its own scope
  math(EXPR next_minor "${Python3_VERSION_MINOR} + 1")
  string(CONCAT oba_python_depends ", python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}~), "
                "python3 (<< ${Python3_VERSION_MAJOR}.${next_minor}), python3-numpy")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libeigen3-dev (>= 3.4), libqhull-dev, coinor-libclp-dev, libsuitesparse-dev, libtbb-dev, libtinygltf-dev, pkg-config${oba_python_depends}")
# `oba view` and `oba render` run the viewer on Node.js (render with Chromium);
# oba.batch imports tqdm for its progress bar, and distributed for a Dask
# cluster; the Blender add-on runs in Blender.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "nodejs${oba_python_recommends}")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "chromium, blender${oba_python_suggests}")
# `cmake --install` puts the Python package in lib/pythonX.Y/dist-packages,
# which Debian's Python searches under /usr/local; under /usr it searches
# lib/python3/dist-packages, where this script moves it in the package.
if(oba_python)
  set(CPACK_OBA_PYTHON_INSTALL_DIR ${OBA_PYTHON_INSTALL_DIR})
  set(CPACK_PRE_BUILD_SCRIPTS ${PROJECT_SOURCE_DIR}/cmake/deb_python_dir.cmake)
endif()
include(CPack)
