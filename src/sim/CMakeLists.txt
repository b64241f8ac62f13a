# sim: revolution driver, periodic convergence, samples (docs/model.md §8); the output table
# and the recorder that writes a run's result folder from it.
add_library(pg_sim STATIC
  simulation.cpp
  revolution_map.cpp
  periodic_report.cpp
  outputs.cpp
  recorder.cpp
)
target_link_libraries(pg_sim PUBLIC pg_dynamics pg_film nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
pg_target_defaults(pg_sim)
