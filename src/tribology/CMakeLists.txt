# tribology: Patir–Cheng / Wu–Zheng factors and Greenwood–Tripp contact (docs/model.md §4–5),
# pressure-dependent viscosity laws (§13).
add_library(pg_tribology STATIC
  flow_factors.cpp
  contact.cpp
  factor_table.cpp
  viscosity.cpp
)
target_link_libraries(pg_tribology PUBLIC pg_core)
pg_target_defaults(pg_tribology)
