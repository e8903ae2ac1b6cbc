oba_add_test(api_tests
  SOURCES scene_build_test.cpp simulation_api_test.cpp
  LIBS oba_api)
