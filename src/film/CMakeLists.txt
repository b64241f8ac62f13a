# film: the gap for one pose — geometry, average Reynolds, cavitation, loads (docs/model.md §2–6),
# and the elastohydrodynamic coupling to the solids' operators (§13).
add_library(pg_film STATIC
  coupled_solve.cpp
  elastic_bodies.cpp
  film_model.cpp
  film_solver.cpp
  film_output.cpp
  gap_elasticity.cpp
)
target_link_libraries(pg_film PUBLIC pg_fem pg_pump pg_tribology pg_elastic PRIVATE fmt::fmt)
pg_target_defaults(pg_film)
