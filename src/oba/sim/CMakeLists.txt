add_library(oba_sim STATIC
  free_flight.cpp
  simulation.cpp)
target_link_libraries(oba_sim PUBLIC oba_world)
