add_library(oba_collision STATIC
  gjk.cpp
  separating_axes.cpp
  separating_plane.cpp
  critical_vertices.cpp
  contact_points.cpp
  broad_phase.cpp
  close_pairs.cpp
  contacts_report.cpp)
target_link_libraries(oba_collision PUBLIC oba_world nlohmann_json::nlohmann_json)
