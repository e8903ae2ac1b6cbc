oba_add_benchmark(sim_bench
  SOURCES free_flight_bench.cpp
  LIBS oba_sim)

# Piles of cubes and spheres, and the Stack: time per frame, QPs per frame and
# the stage split, against the number of close pairs.
oba_add_benchmark(sim_pile_bench
  SOURCES pile_bench.cpp
  LIBS oba_sim oba_scene)
