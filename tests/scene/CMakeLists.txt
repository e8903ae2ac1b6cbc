oba_add_test(scene_tests
  SOURCES
    scene_errors_test.cpp
    scene_world_test.cpp
    obj_file_test.cpp
    mesh_file_test.cpp
    scene_fuzz_test.cpp
  LIBS oba_scene oba_io)
