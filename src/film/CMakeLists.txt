# film: the gap for one pose — geometry, average Reynolds, cavitation, loads (docs/model.md §2–6).
add_library(pg_film STATIC
  film_model.cpp
  film_solver.cpp
  film_output.cpp
)
target_link_libraries(pg_film PUBLIC pg_fem pg_pump pg_tribology)
pg_target_defaults(pg_film)
