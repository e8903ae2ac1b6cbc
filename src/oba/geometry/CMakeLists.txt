add_library(oba_geometry STATIC
  rotation.cpp
  convex_polyhedron.cpp
  mass_properties.cpp
  shape.cpp)
target_link_libraries(oba_geometry PUBLIC oba_options PRIVATE Qhull::qhull_r)
