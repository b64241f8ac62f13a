# fem: periodic structured P1 mesh, fixed-pattern assembly, Cholesky, cavitation (docs/model.md §3.2, §9).
add_library(pg_fem STATIC
  band_ldlt.cpp
  strip_fem.cpp
)
target_link_libraries(pg_fem PUBLIC pg_core Eigen3::Eigen)
pg_target_defaults(pg_fem)
