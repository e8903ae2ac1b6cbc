oba_add_test(collision_tests
  SOURCES
    reference.cpp
    separating_plane_test.cpp
    contact_points_test.cpp
    critical_vertices_test.cpp
    broad_phase_test.cpp
    close_pairs_test.cpp
  LIBS oba_collision)

# Counts heap allocations by replacing the global operator new, which the
# sanitizers' own allocator replaces too: Release builds only.
if(NOT OBA_SANITIZE)
  oba_add_test(collision_allocation_tests
    SOURCES reference.cpp allocation_test.cpp
    LIBS oba_collision)
endif()
