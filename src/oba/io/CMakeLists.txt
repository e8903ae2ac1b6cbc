add_library(oba_io STATIC
  atomic_file.cpp
  stream_file.cpp
  csv.cpp
  trajectory_writer.cpp
  trajectory_reader.cpp
  stats_writer.cpp
  stats_reader.cpp
  triangle_mesh.cpp
  gltf_recorder.cpp
  checkpoint.cpp
  run_outputs.cpp)
# Debian ships tinygltf as a shared library built with its default options
# (nlohmann json, stb image), so no translation unit here defines
# TINYGLTF_IMPLEMENTATION: linking TinyGLTF::TinyGLTF brings the code.
target_link_libraries(oba_io PUBLIC oba_world oba_collision PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
