add_executable(pg_bench_tribology tribology_bench.cpp)
target_link_libraries(pg_bench_tribology PRIVATE pg_tribology benchmark::benchmark benchmark::benchmark_main)
pg_target_defaults(pg_bench_tribology)

add_executable(pg_bench_film film_bench.cpp)
target_link_libraries(pg_bench_film PRIVATE pg_film benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(pg_bench_film PRIVATE PG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pg_target_defaults(pg_bench_film)
