# app: the pistongap command line.
add_library(pg_app STATIC
  check.cpp
  elastic.cpp
  film.cpp
  plot.cpp
  sweep.cpp
  run.cpp
  interrupt.cpp
)
target_link_libraries(pg_app PUBLIC pg_sim pg_study pg_film pg_io pg_pump pg_tribology pg_elastic PRIVATE nlohmann_json::nlohmann_json)
if(PISTONGAP_WITH_MPI)
  target_link_libraries(pg_app PRIVATE MPI::MPI_CXX)
  target_compile_definitions(pg_app PRIVATE PISTONGAP_WITH_MPI)
endif()
pg_target_defaults(pg_app)

add_executable(pistongap main.cpp)
target_link_libraries(pistongap PRIVATE pg_app CLI11::CLI11)
pg_target_defaults(pistongap)
set_target_properties(pistongap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS pistongap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The finite-element helper of `pistongap elastic` (src/app/solid_main.cpp): the one program
# that loads deal.II. Not in the sanitizer build (pg_elastic_fe is not).
if(TARGET pg_elastic_fe)
  add_executable(pistongap-solid solid_main.cpp)
  target_link_libraries(pistongap-solid PRIVATE pg_app pg_elastic_fe CLI11::CLI11)
  pg_target_defaults(pistongap-solid)
  set_target_properties(pistongap-solid PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  install(TARGETS pistongap-solid RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  add_dependencies(pistongap pistongap-solid)
endif()
