oba_add_test(geometry_tests
  SOURCES
    rotation_test.cpp
    convex_polyhedron_test.cpp
    mass_properties_test.cpp
  LIBS oba_geometry)
