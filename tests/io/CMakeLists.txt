oba_add_test(io_tests
  SOURCES
    atomic_file_test.cpp
    csv_test.cpp
    trajectory_test.cpp
    stats_test.cpp
    triangle_mesh_test.cpp
    gltf_recorder_test.cpp
    blender_import_test.cpp
    checkpoint_test.cpp
    run_outputs_test.cpp
  LIBS oba_io oba_sim TinyGLTF::TinyGLTF)
