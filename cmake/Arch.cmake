# The instruction set of the optimised builds (docs/performance.md, instruction set).
# PISTONGAP_ARCH: AUTO (default) compiles Release and RelWithDebInfo builds for x86-64-v3
# (AVX2, FMA) when the configuring machine runs it, else for the compiler's default target;
# OFF the compiler's default target always (a binary for any x86-64); any other value is
# passed as -march=VALUE. Every target of the project gets the same flags (Eigen's alignment
# and packet sizes must agree across translation units). deal.II 9.4 as Debian builds it has
# no vectorisation in its interface (DEAL_II_VECTORIZATION_WIDTH_IN_BITS 0), so its users
# may be compiled for any of these. Debug, sanitizer and fuzz builds keep the default target.
set(PISTONGAP_ARCH "AUTO" CACHE STRING
    "Instruction set of Release builds: AUTO (x86-64-v3 if this machine runs it), OFF, or a -march value")
set(pg_arch "")
if(PISTONGAP_ARCH STREQUAL "AUTO")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
    check_cxx_source_runs(
      "int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") && __builtin_cpu_supports(\"bmi2\") ? 0 : 1; }"
      PISTONGAP_HOST_RUNS_X86_64_V3)
    unset(CMAKE_REQUIRED_FLAGS)
    if(PISTONGAP_HOST_RUNS_X86_64_V3)
      set(pg_arch "x86-64-v3")
    endif()
  endif()
elseif(NOT PISTONGAP_ARCH STREQUAL "OFF" AND NOT PISTONGAP_ARCH STREQUAL "")
  set(pg_arch "${PISTONGAP_ARCH}")
endif()
if(pg_arch)
  message(STATUS "pistongap: Release builds for -march=${pg_arch} (PISTONGAP_ARCH=${PISTONGAP_ARCH})")
  add_compile_options($<$<CONFIG:Release,RelWithDebInfo>:-march=${pg_arch}>)
else()
  message(STATUS "pistongap: Release builds for the compiler's default target")
endif()
