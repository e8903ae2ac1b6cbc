# A CPack pre-build script (CPACK_PRE_BUILD_SCRIPTS, cmake/oba_package.cmake),
# run on the staged files before they are packed. `cmake --install` puts the
# Python package in lib/pythonX.Y/dist-packages (python/CMakeLists.txt),
# which Debian's Python searches under /usr/local; under /usr, where the
# Debian package installs, it searches lib/python3/dist-packages instead, so
# the package's copy is moved there.
if(CPACK_GENERATOR STREQUAL "DEB" AND NOT IS_ABSOLUTE "${CPACK_OBA_PYTHON_INSTALL_DIR}")
  set(usr "${CPACK_TEMPORARY_DIRECTORY}${CPACK_PACKAGING_INSTALL_PREFIX}")
  set(from "${usr}/${CPACK_OBA_PYTHON_INSTALL_DIR}")
  set(to "${usr}/lib/python3/dist-packages")
  if(IS_DIRECTORY "${from}/oba" AND NOT from STREQUAL to)
    file(MAKE_DIRECTORY "${to}")
    file(RENAME "${from}/oba" "${to}/oba")
    # Then the folders left empty: dist-packages, pythonX.Y.
    while(NOT from STREQUAL usr)
      file(GLOB left "${from}/*")
      if(left)
        break()
      endif()
      file(REMOVE_RECURSE "${from}")
      get_filename_component(from "${from}" DIRECTORY)
    endwhile()
  elseif(NOT IS_DIRECTORY "${to}/oba")
    message(FATAL_ERROR "deb_python_dir.cmake: no Python package in ${from}")
  endif()
endif()
