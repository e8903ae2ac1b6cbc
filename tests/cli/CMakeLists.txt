# The oba executable's run (checkpoint, resume) and bench commands.
oba_add_test(cli_tests
  SOURCES resume_test.cpp scene_warnings_test.cpp first_scene_test.cpp
  LIBS oba_io)
target_compile_definitions(cli_tests PRIVATE OBA_EXE="$<TARGET_FILE:oba>")
add_dependencies(cli_tests oba)
