oba_add_test(sim_tests
  SOURCES
    free_flight_test.cpp
    simulation_test.cpp
  LIBS oba_sim)
