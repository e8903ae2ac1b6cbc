# The Blender add-on's tests (docs/blender.md): headless Blender runs
# addon_test.py, which builds a scene by script, exports it, runs oba and
# imports the keys; pose_check judges the imported poses with oba's own
# loader and narrow phase. Each skips (CTest's SKIP_RETURN_CODE 77, with a
# message) when blender is not on the PATH; scripts/setup.sh installs it.
add_executable(pose_check pose_check.cpp)
target_link_libraries(pose_check PRIVATE oba_options oba_scene oba_io oba_collision)

if(TARGET oba)
  set(require sh ${PROJECT_SOURCE_DIR}/tests/viewer/require.sh blender --)
  set(script ${CMAKE_CURRENT_SOURCE_DIR}/addon_test.py)
  foreach(scenario pile paddle report cancel names trajectory install)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/${scenario})
    add_test(NAME blender_addon_${scenario}
      COMMAND ${require} blender -b --factory-startup --python-exit-code 1 --python ${script} --
              ${scenario} $<TARGET_FILE:oba> $<TARGET_FILE:pose_check> ${out}
              ${PROJECT_SOURCE_DIR}/blender ${OBA_BLENDER_ZIP})
    set_tests_properties(blender_addon_${scenario} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
      ENVIRONMENT "BLENDER_USER_SCRIPTS=${out}/user_scripts;BLENDER_USER_CONFIG=${out}/user_config")
  endforeach()
endif()
