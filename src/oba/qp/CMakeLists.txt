# The QP layer: problem, builder, QPS files and two solver backends (Clp, and
# oba's interior-point method). Stands alone: depends on no other layer.
add_library(oba_qp STATIC
  storage.cpp
  problem.cpp
  problem_builder.cpp
  solver.cpp
  clp_solver.cpp
  standard_form.cpp
  row_compressed.cpp
  simplicial_ldlt.cpp
  kkt_system.cpp
  amd_ordering.cpp
  normal_equations.cpp
  supernodal_cholesky.cpp
  interior_point_solver.cpp
  isolated_solver.cpp
  qps.cpp
  polish.cpp)
target_link_libraries(oba_qp PUBLIC oba_options PRIVATE PkgConfig::CLP ${CHOLMOD_LIBRARY} ${AMD_LIBRARY})
target_include_directories(oba_qp PRIVATE ${CHOLMOD_INCLUDE_DIR})
