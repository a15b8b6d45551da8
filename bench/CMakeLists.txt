# Google Benchmark programs. Settled beds are cached in the build tree (RODS_BED_CACHE overrides).
set(RODS_BED_CACHE_DIR "${CMAKE_CURRENT_BINARY_DIR}/beds")
foreach(b bench_step bench_kernels bench_checkpoint bench_deposit)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE rods_app benchmark::benchmark)
  target_include_directories(${b} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${b} PRIVATE RODS_BED_CACHE_DIR="${RODS_BED_CACHE_DIR}")
endforeach()

# Steps a saved bed and prints its hash: what callgrind profiles (bench/README.md).
add_executable(step_bed step_bed.cpp)
target_link_libraries(step_bed PRIVATE rods_app)

# The accuracy-versus-cost study (issue 7).
add_subdirectory(accuracy)

# The round trip of a cache line between two cores (bench/README.md quotes it beside two-thread
# figures: a VM's vCPU placement can change what two threads gain).
add_executable(core_latency core_latency.cpp)
target_link_libraries(core_latency PRIVATE rods_app)
