oba_add_test(scenes_tests
  SOURCES paper_scenes_test.cpp scene_hashes_test.cpp
  LIBS oba_sim oba_scene oba_collision)
