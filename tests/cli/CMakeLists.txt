# The oba executable: run (checkpoint, resume), bench, and the command line
# as a user meets it (messages, exit codes, --json, docs/cli.md); the scenes
# it generates (src/cli/pile_scene.h).
oba_add_test(cli_tests
  SOURCES resume_test.cpp command_line_test.cpp scene_warnings_test.cpp first_scene_test.cpp state_hash_test.cpp
          version_test.cpp pile_scene_test.cpp bench_pile_test.cpp
  LIBS oba_generated_scenes oba_io oba_api nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE OBA_EXE="$<TARGET_FILE:oba>" OBA_PROJECT_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_tests oba)

# `cmake --install` into a temporary prefix, and the installed oba run from it.
add_test(NAME cli_install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR})
set_tests_properties(cli_install PROPERTIES TIMEOUT 120)
