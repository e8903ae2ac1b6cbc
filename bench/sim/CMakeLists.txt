oba_add_benchmark(sim_bench
  SOURCES free_flight_bench.cpp
  LIBS oba_sim)
