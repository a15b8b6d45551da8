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
