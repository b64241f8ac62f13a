# elastic: solid bodies for the elastic gap (docs/model.md §13). pg_elastic holds what the
# film side needs and no deal.II: the body descriptions, the influence operators and their
# FFT application, the transfer to and from the film mesh, the operator cache, Lamé's closed
# form. pg_elastic_fe holds the finite-element solves with deal.II, linked only where a solid
# is solved (its shared libraries take about 0.5 s to load: never in every pistongap start).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

add_library(pg_elastic STATIC
  body.cpp
  influence_operator.cpp
  lame.cpp
  operator_cache.cpp
  surface_transfer.cpp
)
target_link_libraries(pg_elastic PUBLIC pg_core PRIVATE PkgConfig::FFTW3 fmt::fmt)
pg_target_defaults(pg_elastic)

# Not in the sanitizer build (deal.II itself is not instrumented; its templates take minutes
# to compile there): its tests run in the release job.
if(NOT PISTONGAP_SANITIZE)
  add_library(pg_elastic_fe STATIC
    cylinder_fe.cpp
    solid_model.cpp
  )
  # CHOLMOD (SuiteSparse, installed with deal.II) for the solids' Cholesky factorisation,
  # through Eigen's CholmodSupport (docs/architecture.md, dependencies).
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
  target_link_libraries(pg_elastic_fe PUBLIC pg_elastic
                        PRIVATE ${DEAL_II_TARGET_RELEASE} Eigen3::Eigen ${CHOLMOD_LIBRARY})
  target_include_directories(pg_elastic_fe SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
  # deal.II's headers as system headers: the project's warnings apply to its own code only.
  target_include_directories(pg_elastic_fe SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
  pg_target_defaults(pg_elastic_fe)
endif()
if(TARGET pg_elastic_fe)
  # GCC 12's flow analysis reports a null dereference inside Eigen's SparseCompressedBase
  # (nonZeros() of an uncompressed matrix, Eigen 3.4) where none can happen: silenced for
  # this one file, which is the only one that fills an Eigen sparse matrix for CHOLMOD.
  set_source_files_properties(solid_model.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()
