# oba_add_test(NAME SOURCES ... LIBS ... [LABELS ...])
# Builds one GoogleTest program and registers each of its tests with CTest.
# Tests in the default suite carry no label; long scene runs carry the label
# "long" and are left out of scripts/test.sh unless OBA_TEST_LONG=1.
function(oba_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} oba_options GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    OBA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    OBA_SHARED_DIR="${OBA_SHARED_DIR}")
  set(props "")
  if(T_LABELS)
    set(props PROPERTIES LABELS "${T_LABELS}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 ${props})
endfunction()

# One folder per layer (the world types are tested through geometry and
# sim), the public API, then the paper's scenes, the command, the viewer and the Blender add-on.
foreach(area geometry collision qp scene io sim api scenes cli viewer blender)
  add_subdirectory(${area})
endforeach()
