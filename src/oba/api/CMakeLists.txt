# The public API (docs/library.md): oba::Scene and oba::Simulation over the
# layers below, and the version. version.h is generated into the build tree.
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/oba/api/version.h @ONLY)

# The commit, when the build is made from a git checkout.
find_package(Git QUIET)
set(oba_git_commit unknown)
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE oba_git_commit
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT oba_git_commit)
    set(oba_git_commit unknown)
  endif()
endif()

add_library(oba_api STATIC
  scene.cpp
  simulation.cpp
  version.cpp)
target_include_directories(oba_api PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_compile_definitions(oba_api PRIVATE OBA_GIT_COMMIT="${oba_git_commit}")
target_link_libraries(oba_api PUBLIC oba_sim oba_scene oba_io oba_collision oba_qp)
