# elastic: solid bodies for the elastic gap (docs/model.md §13). pg_elastic holds what the
# film side needs (closed forms now; the influence operators next) and no deal.II;
# pg_elastic_fe holds the finite-element solves with deal.II, linked only where a solid is
# solved (its shared libraries take about 0.5 s to load: never in every pistongap start).
add_library(pg_elastic STATIC
  lame.cpp
)
target_link_libraries(pg_elastic PUBLIC pg_core)
pg_target_defaults(pg_elastic)

# Not in the sanitizer build (deal.II itself is not instrumented; its templates take minutes
# to compile there): its tests run in the release job.
if(NOT PISTONGAP_SANITIZE)
  add_library(pg_elastic_fe STATIC
    cylinder_fe.cpp
  )
  target_link_libraries(pg_elastic_fe PUBLIC pg_elastic PRIVATE ${DEAL_II_TARGET_RELEASE})
  # deal.II's headers as system headers: the project's warnings apply to its own code only.
  target_include_directories(pg_elastic_fe SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
  pg_target_defaults(pg_elastic_fe)
endif()
