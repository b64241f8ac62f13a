# pump: nominal kinematics, variable gap edges, chamber pressure (docs/model.md §1, §2.1, §7).
add_library(pg_pump STATIC
  kinematics.cpp
  chamber_pressure.cpp
  pump_model.cpp
)
target_link_libraries(pg_pump PUBLIC pg_io)
pg_target_defaults(pg_pump)
