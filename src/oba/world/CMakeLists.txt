add_library(oba_world STATIC
  material.cpp
  animated_path.cpp
  world.cpp
  definitions.cpp
  state_hash.cpp)
target_link_libraries(oba_world PUBLIC oba_geometry)
