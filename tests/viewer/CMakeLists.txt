# The viewer's tests (docs/viewer.md): the web viewer in headless Chromium
# (Playwright), `oba view` and `oba render`, and the .glb in Blender's own glTF
# importer. Each skips with CTest's SKIP_RETURN_CODE 77 and a message saying
# what is missing when node, chromium, the viewer's node_modules or blender
# is absent; scripts/setup.sh installs them all, so in CI they run.
#
# Their input is a real run of small_scene.json when the oba executable is
# built, and the hand-made folder of make_sample.mjs (same file formats, with
# contacts.csv) in any case, so that the viewer is also tested with contacts
# and without depending on the simulator.
set(here ${CMAKE_CURRENT_SOURCE_DIR})
set(require sh ${here}/require.sh)
set(sample_dir ${CMAKE_CURRENT_BINARY_DIR}/sample)
set(run_dir ${CMAKE_CURRENT_BINARY_DIR}/run)

add_test(NAME viewer_sample COMMAND ${require} node -- node ${here}/make_sample.mjs ${sample_dir})
set_tests_properties(viewer_sample PROPERTIES FIXTURES_SETUP viewer_sample SKIP_RETURN_CODE 77)

add_test(NAME viewer_playwright_sample COMMAND ${require} node -- node ${here}/viewer_test.mjs ${sample_dir})
set_tests_properties(viewer_playwright_sample PROPERTIES
  FIXTURES_REQUIRED viewer_sample SKIP_RETURN_CODE 77 TIMEOUT 120 RESOURCE_LOCK chromium)

if(TARGET oba)
  add_test(NAME viewer_run COMMAND sh ${here}/run_scene.sh $<TARGET_FILE:oba> ${here}/small_scene.json ${run_dir})
  set_tests_properties(viewer_run PROPERTIES FIXTURES_SETUP viewer_run TIMEOUT 120)

  add_test(NAME viewer_playwright_run COMMAND ${require} node -- node ${here}/viewer_test.mjs ${run_dir})
  set_tests_properties(viewer_playwright_run PROPERTIES
    FIXTURES_REQUIRED viewer_run SKIP_RETURN_CODE 77 TIMEOUT 120 RESOURCE_LOCK chromium)

  add_test(NAME viewer_cli COMMAND ${require} node -- node ${here}/cli_test.mjs $<TARGET_FILE:oba> ${run_dir})
  set_tests_properties(viewer_cli PROPERTIES
    FIXTURES_REQUIRED viewer_run SKIP_RETURN_CODE 77 TIMEOUT 120 RESOURCE_LOCK chromium)
  # SIGTERM, SIGINT, SIGHUP and SIGKILL to `oba view` stop its node server.
  add_test(NAME viewer_view_stop COMMAND ${require} node -- node ${here}/view_stop_test.mjs $<TARGET_FILE:oba>)
  set_tests_properties(viewer_view_stop PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)

  # The first look at the bundled scenes (a few frames each). The Hourglass
  # (1000 spheres, 6-14 s a still in software WebGL) and the Robot (300
  # bodies) are slow to draw without a GPU: they run with the long tests.
  add_test(NAME viewer_first_look COMMAND ${require} node -- node ${here}/still_coverage.mjs $<TARGET_FILE:oba>
           stack:3:0 stack:3 stack:3:0:view cubejam:3 cubejam:3:0:view wall:3 jacks:3 pendulum:3 hybrid:3)
  set_tests_properties(viewer_first_look PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RESOURCE_LOCK chromium)
  add_test(NAME viewer_first_look_long COMMAND ${require} node -- node ${here}/still_coverage.mjs $<TARGET_FILE:oba>
           hourglass:1 robot:2)
  set_tests_properties(viewer_first_look_long PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK chromium LABELS long)

  set(blender_dir ${run_dir})
  set(blender_fixture viewer_run)
else()
  set(blender_dir ${sample_dir})
  set(blender_fixture viewer_sample)
endif()

add_test(NAME viewer_blender
  COMMAND ${require} blender -- blender -b --factory-startup --python-exit-code 1
          --python ${here}/blender_import.py -- ${blender_dir}/animation.glb ${blender_dir}/trajectory.csv)
set_tests_properties(viewer_blender PROPERTIES FIXTURES_REQUIRED ${blender_fixture} SKIP_RETURN_CODE 77 TIMEOUT 120)
