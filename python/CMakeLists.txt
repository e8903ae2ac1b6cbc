# The Python package `oba` (docs/python.md): the _oba extension module built
# from python/src/ and the pure-Python files of python/oba/, put together in
# <build>/python/oba so that PYTHONPATH=<build>/python imports it, and
# installed by `cmake --install` into OBA_PYTHON_INSTALL_DIR.
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/oba)
pybind11_add_module(_oba MODULE NO_EXTRAS
  src/module.cpp
  src/scene.cpp
  src/state.cpp
  src/simulation.cpp)
target_link_libraries(_oba PRIVATE oba_options oba_api oba_sim oba_scene oba_io oba_collision oba_qp)
set_target_properties(_oba PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})

set(python_files __init__.py batch.py)
foreach(f ${python_files})
  configure_file(oba/${f} ${package_dir}/${f} COPYONLY)
endforeach()

set(OBA_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE PATH
    "Where `cmake --install` puts the oba package (relative: under CMAKE_INSTALL_PREFIX, /usr/local by default)")
install(TARGETS _oba LIBRARY DESTINATION ${OBA_PYTHON_INSTALL_DIR}/oba)
list(TRANSFORM python_files PREPEND oba/)
install(FILES ${python_files} DESTINATION ${OBA_PYTHON_INSTALL_DIR}/oba)

if(OBA_BUILD_TESTS)
  # The whole pytest suite as one CTest test, against the build's package.
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/tests -q -p no:cacheprovider)
  set_tests_properties(python_tests PROPERTIES
    TIMEOUT 300
    # No __pycache__ folders in the source tree.
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};OBA_EXE=$<TARGET_FILE:oba>;OBA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
