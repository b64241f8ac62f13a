# app: the pistongap command line.
add_library(pg_app STATIC
  check.cpp
  film.cpp
  field_output.cpp
  plot.cpp
  run.cpp
)
target_link_libraries(pg_app PUBLIC pg_sim pg_film pg_io pg_pump pg_tribology PRIVATE nlohmann_json::nlohmann_json)
pg_target_defaults(pg_app)

add_executable(pistongap main.cpp)
target_link_libraries(pistongap PRIVATE pg_app CLI11::CLI11)
pg_target_defaults(pistongap)
set_target_properties(pistongap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS pistongap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
