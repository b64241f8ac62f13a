# sim: revolution driver, periodic convergence, samples (docs/model.md §8).
add_library(pg_sim STATIC
  simulation.cpp
)
target_link_libraries(pg_sim PUBLIC pg_dynamics pg_film PRIVATE fmt::fmt)
pg_target_defaults(pg_sim)
