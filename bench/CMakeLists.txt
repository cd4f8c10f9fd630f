# Benchmarks: throughput of the engine on dense settled beds (see docs/PERFORMANCE.md).
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(BENCH_SOURCES)
  add_executable(sheetflow_bench ${BENCH_SOURCES})
  target_link_libraries(sheetflow_bench PRIVATE sheetflow_core sheetflow_warnings benchmark::benchmark)
  # Settled beds are cached here (keyed by a hash of the case), so only the first run settles them.
  target_compile_definitions(sheetflow_bench PRIVATE
                             SHEETFLOW_BENCH_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/settled_beds")
endif()

# Cross-code comparison with LAMMPS and LIGGGHTS (bench/compare.sh, bench/compare/RESULTS.md).
add_executable(sheetflow_compare_bed ${CMAKE_CURRENT_SOURCE_DIR}/compare/compare_bed.cpp)
target_link_libraries(sheetflow_compare_bed PRIVATE sheetflow_core sheetflow_warnings)

# The King case's step against body order and threads (docs/PERFORMANCE.md, "Threads on the King bed").
add_executable(sheetflow_king_order ${CMAKE_CURRENT_SOURCE_DIR}/compare/king_order.cpp)
target_link_libraries(sheetflow_king_order PRIVATE sheetflow_core sheetflow_warnings)

# The fixed cost of an OpenMP region and of a barrier (docs/PERFORMANCE.md, session 17).
add_executable(sheetflow_omp_sync_cost ${CMAKE_CURRENT_SOURCE_DIR}/compare/omp_sync_cost.cpp)
target_link_libraries(sheetflow_omp_sync_cost PRIVATE sheetflow_warnings OpenMP::OpenMP_CXX)
