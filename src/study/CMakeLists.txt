# study: sweep files, case expansion (derived parameters), the sweep runner and its index.
add_library(pg_study STATIC
  sweep.cpp
  runner.cpp
)
target_link_libraries(pg_study PUBLIC pg_io pg_pump pg_sim PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
pg_target_defaults(pg_study)
