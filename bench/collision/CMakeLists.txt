oba_add_benchmark(collision_bench
  SOURCES collision_bench.cpp
  LIBS oba_collision)
