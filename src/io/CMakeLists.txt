# io: the case-file schema, loading and validation, resolved-case output.
add_library(pg_io STATIC
  schema.cpp
  toml_support.cpp
  loader.cpp
  pressure_table.cpp
  resolved.cpp
  pose.cpp
  fields.cpp
  result_folder.cpp
)
target_link_libraries(pg_io PUBLIC pg_core pg_tribology PRIVATE tomlplusplus::tomlplusplus)
pg_target_defaults(pg_io)
