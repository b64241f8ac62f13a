# The parsers' fuzz entries (docs/reliability.md): a library that both builds use, the
# corpus regression test of the normal build (tests/) and, with PISTONGAP_FUZZ (clang), one
# libFuzzer executable per entry: fuzz_case, fuzz_pose, fuzz_sweep, fuzz_table, fuzz_set,
# fuzz_units. study/sweep.cpp is compiled in directly: the sweep parser without the runner
# and the simulation layers below it.
add_library(pg_fuzz_entries STATIC entries.cpp ${PROJECT_SOURCE_DIR}/src/study/sweep.cpp)
target_include_directories(pg_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pg_fuzz_entries PRIVATE PG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(pg_fuzz_entries PUBLIC pg_io pg_pump PRIVATE tomlplusplus::tomlplusplus)
pg_target_defaults(pg_fuzz_entries)

if(PISTONGAP_FUZZ)
  foreach(entry case pose sweep table set units)
    add_executable(fuzz_${entry} target.cpp)
    target_compile_definitions(fuzz_${entry} PRIVATE PG_FUZZ_ENTRY=${entry}_input)
    target_link_libraries(fuzz_${entry} PRIVATE pg_fuzz_entries)
    target_link_options(fuzz_${entry} PRIVATE -fsanitize=fuzzer)
    pg_target_defaults(fuzz_${entry})
    set_target_properties(fuzz_${entry} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  endforeach()
endif()
