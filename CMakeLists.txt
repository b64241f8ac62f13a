cmake_minimum_required(VERSION 3.25)
project(pistongap VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Piston/bore lubricated gap simulator for swash-plate axial piston pumps")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PISTONGAP_WERROR "Treat compiler warnings as errors" OFF)
option(PISTONGAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PISTONGAP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PISTONGAP_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(PISTONGAP_MPI "AUTO" CACHE STRING "MPI for sweeps across nodes: ON, OFF or AUTO (if found)")
# The fuzz build (preset "fuzz", clang): only the parsers' layers and their libFuzzer targets,
# everything instrumented for libFuzzer with ASan and UBSan (docs/reliability.md).
option(PISTONGAP_FUZZ "Build only the parsers and their libFuzzer targets (clang)" OFF)

include(cmake/Warnings.cmake)

if(PISTONGAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PISTONGAP_FUZZ needs clang (libFuzzer): use the \"fuzz\" preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  find_package(tomlplusplus REQUIRED)
  find_package(fmt REQUIRED)
  execute_process(COMMAND ${CMAKE_COMMAND} -DCOMMIT=fuzz
                          -DOUTPUT=${CMAKE_BINARY_DIR}/generated/pistongap/git_commit.hpp
                          -P ${CMAKE_SOURCE_DIR}/cmake/GitCommit.cmake)
  configure_file(src/core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/pistongap/version.hpp @ONLY)
  add_subdirectory(src/core)
  add_subdirectory(src/tribology)
  add_subdirectory(src/io)
  add_subdirectory(src/pump)
  add_subdirectory(fuzz)
  return()
endif()

include(cmake/Arch.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)
# deal.II 9.4 (libdeal.ii-dev): the solids' finite elements (src/elastic, pg_elastic_fe only).
find_package(deal.II 9.4 REQUIRED HINTS /usr/share/cmake/deal.II)
include(${DEAL_II_TARGET_CONFIG})
set(PISTONGAP_WITH_MPI OFF)
if(NOT PISTONGAP_MPI STREQUAL "OFF")
  if(PISTONGAP_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    set(PISTONGAP_WITH_MPI ON)
  endif()
endif()
message(STATUS "pistongap: MPI sweeps ${PISTONGAP_WITH_MPI}")

# Version header: the project version (version.hpp, at configure) and the git commit the
# sources are at (git_commit.hpp, rewritten at every build by the pg_git_commit target when
# the commit changed; cmake/GitCommit.cmake).
set(PISTONGAP_GIT_COMMIT_ARGS -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DOUTPUT=${CMAKE_BINARY_DIR}/generated/pistongap/git_commit.hpp
    -P ${CMAKE_SOURCE_DIR}/cmake/GitCommit.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${PISTONGAP_GIT_COMMIT_ARGS})
add_custom_target(pg_git_commit
                  COMMAND ${CMAKE_COMMAND} ${PISTONGAP_GIT_COMMIT_ARGS}
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/pistongap/git_commit.hpp
                  COMMENT "pistongap: the git commit for the version header")
# The Python package (python/pistongap: the API, and pistongap.plot, which `pistongap plot`
# runs): its compiled module pistongap._core (pybind11, src/python) for Debian's
# /usr/bin/python3, not in the sanitizer build (the interpreter is not instrumented).
# In the build tree: build/<preset>/python (PYTHONPATH); installed into the interpreter's
# dist-packages under the prefix. `pistongap plot` finds the package in the build tree, the
# source tree or the installed one (version.hpp).
include(GNUInstallDirs)
set(PISTONGAP_PYTHON "AUTO" CACHE STRING "The Python module pistongap._core: ON, OFF or AUTO")
set(PISTONGAP_WITH_PYTHON OFF)
if(NOT PISTONGAP_PYTHON STREQUAL "OFF" AND NOT PISTONGAP_SANITIZE)
  # The python3 first on PATH may be another interpreter, without numpy (docs/python.md).
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the module is for")
  endif()
  set(PYBIND11_FINDPYTHON ON)
  if(PISTONGAP_PYTHON STREQUAL "ON")
    find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
    find_package(pybind11 2.10 CONFIG REQUIRED)
  else()
    find_package(Python 3 COMPONENTS Interpreter Development.Module)
    find_package(pybind11 2.10 CONFIG)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(PISTONGAP_WITH_PYTHON ON)
    # The static layers are linked into the module (a shared object).
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  endif()
endif()
message(STATUS "pistongap: Python module ${PISTONGAP_WITH_PYTHON}")
if(PISTONGAP_WITH_PYTHON)
  set(PISTONGAP_PYTHON_SITE
      ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
      CACHE STRING "Where cmake --install puts the package, under the prefix")
else()
  set(PISTONGAP_PYTHON_SITE ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages
      CACHE STRING "Where cmake --install puts the package, under the prefix")
endif()
set(PISTONGAP_PYTHON_DIR ${CMAKE_SOURCE_DIR}/python)
set(PISTONGAP_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python)
set(PISTONGAP_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_PREFIX}/${PISTONGAP_PYTHON_SITE})
install(DIRECTORY python/pistongap DESTINATION ${PISTONGAP_PYTHON_SITE}
        PATTERN "__pycache__" EXCLUDE)
configure_file(src/core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/pistongap/version.hpp @ONLY)

add_subdirectory(src/core)
add_subdirectory(src/io)
add_subdirectory(src/pump)
add_subdirectory(src/fem)
add_subdirectory(src/film)
add_subdirectory(src/dynamics)
add_subdirectory(src/sim)
add_subdirectory(src/study)
add_subdirectory(src/tribology)
add_subdirectory(src/elastic)
add_subdirectory(src/app)
if(PISTONGAP_WITH_PYTHON)
  add_subdirectory(src/python)
endif()
add_subdirectory(fuzz)

if(PISTONGAP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(PISTONGAP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
