add_library(oba_sim STATIC
  free_flight.cpp
  islands.cpp
  position_qp.cpp
  position_update.cpp
  stage_qp.cpp
  contact_warm_start.cpp
  pair_warm_start.cpp
  friction_cone.cpp
  response_bodies.cpp
  momentum_update.cpp
  acceleration_update.cpp
  retroactive_detection.cpp
  frame_loop.cpp)
# oneTBB (Debian's libtbb-dev) runs the islands of a frame on all cores.
find_package(TBB REQUIRED)
target_link_libraries(oba_sim PUBLIC oba_world oba_collision oba_qp PRIVATE TBB::tbb)
