# dynamics: the SUNDIALS CVODES wrapper and the micro-motion models (docs/model.md §8).
add_library(pg_dynamics STATIC
  stiff_integrator.cpp
  micro_motion.cpp
  dynamic_model.cpp
  quasistatic_model.cpp
  periodic_orbit.cpp
)
target_link_libraries(pg_dynamics PUBLIC pg_core pg_film PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared fmt::fmt)
pg_target_defaults(pg_dynamics)
