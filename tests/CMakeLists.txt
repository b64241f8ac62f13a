include(GoogleTest)

# One executable per label (and a few of their own); each test carries its label through
# gtest_discover_tests. An executable links only the layers it tests (target_link_libraries
# after the call); the e2e suites run the pistongap binary and link none.
function(pg_test_suite name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    PG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PG_BINARY="$<TARGET_FILE:pistongap>")
  pg_target_defaults(${name})
  # A test that skips itself (GTEST_SKIP, with its reason) shows as skipped, not passed.
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60
                       SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endfunction()

pg_test_suite(pg_unit_tests unit
  unit/units_test.cpp
  unit/elastic_test.cpp
  unit/flow_factors_test.cpp
  unit/contact_test.cpp
  unit/viscosity_test.cpp
  unit/schema_test.cpp
  unit/loader_test.cpp
  unit/kinematics_test.cpp
  unit/dynamic_model_test.cpp
  unit/coupled_stop_test.cpp
  unit/chamber_pressure_test.cpp
  unit/strip_fem_test.cpp
  unit/band_ldlt_test.cpp
  unit/film_velocity_jacobian_test.cpp
  unit/film_mesh_test.cpp
  unit/film_floor_test.cpp
  unit/sweep_test.cpp
  unit/outputs_test.cpp
  unit/shipped_files_test.cpp
  unit/input_files_test.cpp
  unit/periodic_report_test.cpp
)
# Every layer from core/ to study/ has unit tests here; study/ and sim/ bring the layers below.
target_link_libraries(pg_unit_tests PRIVATE pg_app pg_study pg_sim nlohmann_json::nlohmann_json)

# Heap allocations in the time loop, counted by interposing malloc: not under the
# sanitizers, which interpose it themselves.
if(NOT PISTONGAP_SANITIZE)
  pg_test_suite(pg_allocation_tests unit
    unit/allocation_test.cpp
  )
  target_link_libraries(pg_allocation_tests PRIVATE pg_dynamics)
endif()

pg_test_suite(pg_verification_tests verification
  verification/fem_mms_test.cpp
  verification/film_verification_test.cpp
  verification/ehd_verification_test.cpp
  verification/stiff_integrator_test.cpp
  verification/periodic_orbit_test.cpp
  verification/pump_periodic_test.cpp
  verification/pump_simulation_test.cpp
  verification/revolution_rollback_test.cpp
)
target_link_libraries(pg_verification_tests PRIVATE pg_fem pg_film pg_dynamics pg_sim)

# The whole-run mesh study (about a minute in a release build): its own executable so that
# the sanitizer job can leave it out by name (.ci/run).
pg_test_suite(pg_mesh_convergence_tests verification
  verification/pump_mesh_convergence_test.cpp
)
target_link_libraries(pg_mesh_convergence_tests PRIVATE pg_sim)

pg_test_suite(pg_regression_tests regression
  regression/baseline_regression_test.cpp
)
target_link_libraries(pg_regression_tests PRIVATE pg_sim nlohmann_json::nlohmann_json)
# The instruction set this build's optimised code is for (cmake/Arch.cmake): the golden
# values name theirs.
target_compile_definitions(pg_regression_tests PRIVATE
                           PG_BUILD_ARCH="$<$<CONFIG:Release,RelWithDebInfo>:${pg_arch}>")

pg_test_suite(pg_e2e_tests e2e
  e2e/cli_test.cpp
  e2e/bad_cases_test.cpp
  e2e/film_cli_test.cpp
  e2e/run_cli_test.cpp
  e2e/plot_cli_test.cpp
  e2e/sweep_cli_test.cpp
  e2e/result_folder_test.cpp
)
add_dependencies(pg_e2e_tests pistongap)
# The exit codes come from core/; everything else is the pistongap binary.
target_link_libraries(pg_e2e_tests PRIVATE pg_core nlohmann_json::nlohmann_json)

# The fuzz corpus replayed through the parser entries of fuzz/ (docs/reliability.md).
pg_test_suite(pg_fuzz_corpus_tests unit
  unit/fuzz_corpus_test.cpp
)
target_link_libraries(pg_fuzz_corpus_tests PRIVATE pg_fuzz_entries)

# The solids' finite elements (deal.II) against closed forms: their own executable, the only
# one that loads deal.II's libraries. Not under the sanitizers: deal.II itself is not
# instrumented, and its templates take minutes to compile with them (.ci/run).
if(NOT PISTONGAP_SANITIZE)
  pg_test_suite(pg_elastic_tests verification
    verification/elastic_lame_test.cpp
    verification/elastic_operator_test.cpp
    verification/elastic_user_mesh_test.cpp
  )
  # gmsh's C++ API (libgmsh-dev, which deal.II reads .msh files with) writes the user mesh.
  find_library(GMSH_LIBRARY gmsh REQUIRED)
  target_link_libraries(pg_elastic_tests PRIVATE pg_elastic_fe ${GMSH_LIBRARY})

  # `pistongap elastic` end to end: it needs the pistongap-solid helper, which is not built
  # under the sanitizers either.
  pg_test_suite(pg_elastic_cli_tests e2e
    e2e/elastic_cli_test.cpp
  )
  add_dependencies(pg_elastic_cli_tests pistongap pistongap-solid)
  target_link_libraries(pg_elastic_cli_tests PRIVATE pg_core nlohmann_json::nlohmann_json)
endif()

# The Python API (python/pistongap, docs/python.md): pytest through /usr/bin/python3, one
# CTest test per file of tests/python, label `python`, against the build tree's package and
# binary.
if(PISTONGAP_WITH_PYTHON)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file IN LISTS python_tests)
    get_filename_component(stem ${file} NAME_WE)
    add_test(NAME python.${stem}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${stem} PROPERTIES
      LABELS python
      ENVIRONMENT "PYTHONPATH=${PISTONGAP_PYTHON_BUILD_DIR};PISTONGAP_BINARY=$<TARGET_FILE:pistongap>;PG_SOURCE_DIR=${PROJECT_SOURCE_DIR};PISTONGAP_BUILD_DIR=${CMAKE_BINARY_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
