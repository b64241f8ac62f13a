# core: units, errors, small math. No physics.
add_library(pg_core STATIC
  units.cpp
)
target_include_directories(pg_core PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(pg_core PUBLIC fmt::fmt)
pg_target_defaults(pg_core)
if(TARGET pg_git_commit)
  add_dependencies(pg_core pg_git_commit)  # version.hpp includes the generated git_commit.hpp
endif()
