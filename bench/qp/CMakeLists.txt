# QP layer benchmarks.
# position_update: Google Benchmark, oba vs Clp on synthetic position-update QPs.
oba_add_benchmark(qp_position_update_bench
  SOURCES position_update_bench.cpp ${PROJECT_SOURCE_DIR}/tests/qp/synthetic_position_update.cpp
  LIBS oba_qp)
target_include_directories(qp_position_update_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/qp)

# maros_meszaros_table: a plain program printing per-problem results and, per
# backend, the success count and shifted geometric mean of time.
add_executable(qp_maros_meszaros_table maros_meszaros_table.cpp)
target_link_libraries(qp_maros_meszaros_table PRIVATE oba_qp oba_options)
target_compile_definitions(qp_maros_meszaros_table PRIVATE OBA_SHARED_DIR="${OBA_SHARED_DIR}")

# stage_qp_bench: a plain program timing the interior-point method's two
# linear systems on folders of dumped stage QPs (oba run --dump-qp).
add_executable(qp_stage_qp_bench stage_qp_bench.cpp)
target_link_libraries(qp_stage_qp_bench PRIVATE oba_qp oba_options)

# supernodal_cholesky: Google Benchmark, CHOLMOD's simplicial factorisation
# against oba's supernodal one on the normal equations of synthetic piles.
oba_add_benchmark(qp_supernodal_cholesky_bench
  SOURCES supernodal_cholesky_bench.cpp ${PROJECT_SOURCE_DIR}/tests/qp/synthetic_position_update.cpp
  LIBS oba_qp)
target_include_directories(qp_supernodal_cholesky_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/qp ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(qp_supernodal_cholesky_bench PRIVATE ${CHOLMOD_LIBRARY})
