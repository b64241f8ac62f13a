# dynamics: the SUNDIALS CVODE wrapper (docs/model.md §8); the multibody model follows (issue 4).
add_library(pg_dynamics STATIC
  stiff_integrator.cpp
  piston_model.cpp
)
target_link_libraries(pg_dynamics PUBLIC pg_core pg_film PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared fmt::fmt)
pg_target_defaults(pg_dynamics)
