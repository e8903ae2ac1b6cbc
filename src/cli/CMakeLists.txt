# The oba executable: one file per sub-command.
add_executable(oba
  main.cpp
  progress.cpp
  interrupt.cpp
  scene_warnings.cpp
  run_command.cpp
  bench_command.cpp
  info_command.cpp
  validate_command.cpp
  contacts_command.cpp
  qp_command.cpp
  view_command.cpp)
target_link_libraries(oba PRIVATE oba_options oba_sim oba_scene oba_io oba_collision oba_qp nlohmann_json::nlohmann_json CLI11::CLI11)
# `oba view` and `oba render` find the viewer's scripts in the source tree.
target_compile_definitions(oba PRIVATE OBA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
