# oba_add_benchmark(NAME SOURCES ... LIBS ...): one Google Benchmark program.
function(oba_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} oba_options benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE
    OBA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    OBA_SHARED_DIR="${OBA_SHARED_DIR}")
endfunction()

foreach(area collision qp sim)
  add_subdirectory(${area})
endforeach()
