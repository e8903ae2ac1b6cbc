oba_add_test(collision_tests
  SOURCES
    reference.cpp
    separating_plane_test.cpp
    contact_points_test.cpp
    critical_vertices_test.cpp
    broad_phase_test.cpp
    close_pairs_test.cpp
    allocation_test.cpp
  LIBS oba_collision)
