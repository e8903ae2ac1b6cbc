# QP layer tests. The synthetic position-update generator is shared with bench/qp.
oba_add_test(qp_test
  SOURCES
    storage_test.cpp
    problem_builder_test.cpp
    qps_test.cpp
    backends_test.cpp
    infeasibility_test.cpp
    warm_start_test.cpp
    stall_test.cpp
    kkt_system_test.cpp
    normal_equations_test.cpp
    supernodal_cholesky_test.cpp
    simplicial_ldlt_test.cpp
    amd_ordering_test.cpp
    isolated_solver_test.cpp
    synthetic_position_update.cpp
  LIBS oba_qp)
# supernodal_cholesky_test builds CHOLMOD's view of its matrices, and
# amd_ordering_test compares with cholmod_amd.
target_include_directories(qp_test PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(qp_test PRIVATE ${CHOLMOD_LIBRARY})

# Maros-Meszaros: the problems with n < 1000 by default, the whole set as a long test.
oba_add_test(qp_maros_meszaros_test SOURCES maros_meszaros_test.cpp LIBS oba_qp)
oba_add_test(qp_maros_meszaros_long_test SOURCES maros_meszaros_test.cpp LIBS oba_qp LABELS long)
target_compile_definitions(qp_maros_meszaros_long_test PRIVATE OBA_MM_ALL=1)
