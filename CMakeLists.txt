cmake_minimum_required(VERSION 3.22)
# C is enabled because HDF5's CMake module needs it.
project(rods VERSION 0.7.0 LANGUAGES C CXX)  # the one version: kRodsVersion (io/rods_version.hpp.in)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(RODS_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined or thread")
option(RODS_BUILD_BENCH "Build the Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra)
# No errno from sqrt and friends: the hot loops' square roots compile to one instruction without a
# branch around it. Results are the same bits (IEEE sqrt is exact); nothing here reads errno.
add_compile_options(-fno-math-errno)
# No fused multiply-add unless written: the SSE2 paths and their scalar references (and builds
# with -march=native or on AArch64) then round the same way.
add_compile_options(-ffp-contract=off)
# The vector extension the build targets (x86-64 only). AVX2 gives the same bits as SSE2 (the
# same IEEE operations; no FMA, as above) in 15 % fewer instructions per step (bench/README.md).
# auto: AVX2 when the building machine has it. A binary built for AVX2 refuses, with a message,
# to start on a CPU without it (apps/isa_guard.cpp).
set(RODS_ISA "auto" CACHE STRING "x86-64 vector extension: auto (avx2 if this machine has it), avx2 or baseline (SSE2)")
set_property(CACHE RODS_ISA PROPERTY STRINGS auto avx2 baseline)
set(RODS_ISA_USED "baseline")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  if(RODS_ISA STREQUAL "auto")
    include(CheckCXXSourceRuns)
    check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") ? 0 : 1; }" RODS_HOST_HAS_AVX2)
    if(RODS_HOST_HAS_AVX2)
      set(RODS_ISA_USED "avx2")
    endif()
  elseif(RODS_ISA STREQUAL "avx2")
    set(RODS_ISA_USED "avx2")
  elseif(NOT RODS_ISA STREQUAL "baseline")
    message(FATAL_ERROR "RODS_ISA = '${RODS_ISA}': use auto, avx2 or baseline")
  endif()
elseif(RODS_ISA STREQUAL "avx2")
  message(FATAL_ERROR "RODS_ISA = avx2 needs an x86-64 target (this is ${CMAKE_SYSTEM_PROCESSOR})")
endif()
if(RODS_ISA_USED STREQUAL "avx2")
  add_compile_options(-mavx2)
endif()
# GCC notes that 32-byte vectors (core/lanes4.hpp) are passed differently with and without AVX;
# they are inline and never cross between objects built with different flags.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-psabi)
endif()
message(STATUS "rods: vector extension ${RODS_ISA_USED} (RODS_ISA = ${RODS_ISA})")
if(RODS_SANITIZE)
  add_compile_options(-fsanitize=${RODS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${RODS_SANITIZE})
  if(RODS_SANITIZE MATCHES "undefined")
    # oneTBB's graph tasks downcast after destruction inside its own headers (a false vptr report
    # in TBB); rods itself has no virtual classes for the check to cover.
    add_compile_options(-fno-sanitize=vptr)
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(cereal REQUIRED)
find_package(Catch2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
if(RODS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(core)
add_subdirectory(parallel)
add_subdirectory(io)
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)
if(RODS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
