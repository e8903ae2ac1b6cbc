# The public API (docs/library.md): oba::Scene and oba::Simulation over the
# layers below, and the version. version.h is generated into the build tree
# when CMake configures, git_commit.h at every build (cmake/git_commit.cmake).
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/oba/api/version.h @ONLY)
set(oba_git_commit_header ${PROJECT_BINARY_DIR}/generated/oba/api/git_commit.h)
add_custom_target(oba_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${oba_git_commit_header}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${oba_git_commit_header}
  COMMENT "The commit of oba --version")

add_library(oba_api STATIC
  scene.cpp
  simulation.cpp
  version.cpp)
add_dependencies(oba_api oba_git_commit)
target_include_directories(oba_api PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(oba_api PUBLIC oba_sim oba_scene oba_io oba_collision oba_qp)
