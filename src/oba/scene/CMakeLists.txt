add_library(oba_scene STATIC
  diagnostics.cpp
  json_document.cpp
  value_range.cpp
  field_reader.cpp
  mesh_part.cpp
  obj_file.cpp
  stl_file.cpp
  shape_builder.cpp
  shape_reader.cpp
  overlap_validation.cpp
  scene_builder.cpp
  scene_loader.cpp)
target_link_libraries(oba_scene PUBLIC oba_world nlohmann_json::nlohmann_json PRIVATE oba_collision)
