oba_add_test(scene_tests
  SOURCES
    scene_errors_test.cpp
    scene_world_test.cpp
    obj_file_test.cpp
    mesh_file_test.cpp
    scene_fuzz_test.cpp
  LIBS oba_scene oba_io oba_collision)

# docs/scene.schema.json against the bundled scenes and, on mutated scenes,
# against the loader (`oba validate`); Debian's python3-jsonschema.
if(TARGET oba)
  add_test(NAME scene_schema
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/schema_test.py $<TARGET_FILE:oba> ${PROJECT_SOURCE_DIR})
  set_tests_properties(scene_schema PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
