add_executable(pg_bench_tribology tribology_bench.cpp)
target_link_libraries(pg_bench_tribology PRIVATE pg_tribology benchmark::benchmark benchmark::benchmark_main)
pg_target_defaults(pg_bench_tribology)

add_executable(pg_bench_film film_bench.cpp)
target_link_libraries(pg_bench_film PRIVATE pg_film benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(pg_bench_film PRIVATE PG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pg_target_defaults(pg_bench_film)

# The elastic operators: building (deal.II, CHOLMOD), loading from the cache, applying both
# to a film field with the transfers (docs/performance.md). Not under the sanitizers.
if(TARGET pg_elastic_fe)
  add_executable(pg_bench_elastic elastic_bench.cpp)
  target_link_libraries(pg_bench_elastic PRIVATE pg_app pg_elastic_fe benchmark::benchmark)
  target_compile_definitions(pg_bench_elastic PRIVATE PG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  pg_target_defaults(pg_bench_elastic)
endif()

# The benchmarks must keep running as the code changes: each is run once, briefly, under
# ctest (label e2e). Nothing is timed or compared here; `pistongap bench` and these
# executables are what measure (docs/performance.md).
add_test(NAME BenchSmoke.Tribology COMMAND pg_bench_tribology --benchmark_min_time=0.001)
add_test(NAME BenchSmoke.Film COMMAND pg_bench_film --benchmark_filter=/20/ --benchmark_min_time=0.001)
set_tests_properties(BenchSmoke.Tribology BenchSmoke.Film PROPERTIES LABELS e2e)
if(TARGET pg_bench_elastic)
  # A coarse grid keeps the smoke run short; the cache goes to the build tree.
  add_test(NAME BenchSmoke.Elastic COMMAND pg_bench_elastic --benchmark_min_time=0.001)
  set_tests_properties(BenchSmoke.Elastic PROPERTIES LABELS e2e ENVIRONMENT
    "PG_BENCH_ELASTIC_SET=elastic.grid_circumferential=8,elastic.grid_axial=4;PISTONGAP_CACHE_DIR=${CMAKE_BINARY_DIR}/bench-elastic-cache")
endif()
