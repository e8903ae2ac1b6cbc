# The scenes the command generates (pile_scene.h: `oba bench pile --cubes N`),
# a library of their own so that tests/cli builds the same ones.
add_library(oba_generated_scenes STATIC pile_scene.cpp)
target_link_libraries(oba_generated_scenes PUBLIC oba_api PRIVATE oba_options nlohmann_json::nlohmann_json)

# The oba executable: one file per sub-command.
add_executable(oba
  main.cpp
  command_line.cpp
  data_dir.cpp
  option_checks.cpp
  progress.cpp
  interrupt.cpp
  scene_file.cpp
  run_command.cpp
  bench_command.cpp
  info_command.cpp
  validate_command.cpp
  contacts_command.cpp
  qp_command.cpp
  view_command.cpp)
target_link_libraries(oba PRIVATE oba_options oba_generated_scenes oba_api oba_sim oba_scene oba_io oba_collision oba_qp nlohmann_json::nlohmann_json CLI11::CLI11)
# What oba needs at run time, the viewer that `oba view` and `oba render`
# serve and the bundled scenes of `oba bench`, it finds in PREFIX/share/oba
# when installed, else in the source tree (data_dir.h).
include(GNUInstallDirs)
file(RELATIVE_PATH oba_data_from_bin "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_DATADIR}/oba")
target_compile_definitions(oba PRIVATE
  OBA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OBA_INSTALL_DATA_DIR="${oba_data_from_bin}")

# `cmake --install build/release --prefix PREFIX` (README.md): the command,
# the viewer with its npm packages (three and uPlot for the page,
# playwright-core for `oba render`) and the scenes with their meshes.
install(TARGETS oba RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# node_modules on its own, from its real path, so that its files are copied
# even where it is a symbolic link (as in a git worktree), which install
# would copy as the link.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/viewer/ DESTINATION ${CMAKE_INSTALL_DATADIR}/oba/viewer
        MESSAGE_NEVER PATTERN node_modules EXCLUDE)
file(REAL_PATH ${PROJECT_SOURCE_DIR}/viewer/node_modules oba_viewer_modules)
install(DIRECTORY ${oba_viewer_modules}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/oba/viewer/node_modules
        USE_SOURCE_PERMISSIONS MESSAGE_NEVER OPTIONAL)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/oba/scenes MESSAGE_NEVER)
