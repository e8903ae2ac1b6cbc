oba_add_test(sim_warm_start_tests
  SOURCES warm_start_test.cpp
  LIBS oba_sim)

oba_add_test(sim_tests
  SOURCES
    free_flight_test.cpp
    simulation_test.cpp
    response_test.cpp
    cone_iteration_test.cpp
    frame_test.cpp
    position_update_test.cpp
    random_scenes_test.cpp
    settling_test.cpp
    qp_log_test.cpp
    hybrid_test.cpp
    pendulum_test.cpp
    state_hash_test.cpp
    islands_test.cpp
  LIBS oba_sim oba_scene)

# Minutes-long runs (CTest label "long"): the issue's 50 piles of 20 to 100
# bodies, the paper's Stack at rest, and threads on Cubejam and Many-piles.
oba_add_test(sim_long_tests
  SOURCES random_piles_long_test.cpp stack_long_test.cpp threads_long_test.cpp
  LIBS oba_sim oba_scene
  LABELS long)

# Whole frames of Cubejam allocate nothing outside the QP layer once warmed
# up. It interposes malloc, which the sanitizers' allocator replaces too:
# Release builds only.
if(NOT OBA_SANITIZE)
  oba_add_test(sim_allocation_tests
    SOURCES frame_allocation_test.cpp
    LIBS oba_sim oba_scene ${CMAKE_DL_LIBS})
endif()
