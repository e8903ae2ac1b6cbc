oba_add_test(collision_tests
  SOURCES
    reference.cpp
    separating_plane_test.cpp
  LIBS oba_collision)
