add_library(rods_app stop_signals.cpp deposition_run.cpp analyze_run.cpp averaged_packing.cpp
            campaign.cpp campaign_plan.cpp campaign_report.cpp process_pool.cpp
            run_status.cpp slurm_launcher.cpp campaign_status.cpp
            settled_bed.cpp scaling_bench.cpp core_round_trip.cpp
            checkpoint_keeper.cpp progress_printer.cpp test_hooks.cpp)
target_include_directories(rods_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rods_app PUBLIC rods_parallel rods_io rods_analysis)
# The campaign runs the figure scripts of this source tree.
target_compile_definitions(rods_app PRIVATE RODS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The program: one file per command (apps/commands/).
add_executable(rods rods.cpp commands/deposit.cpp commands/resume.cpp commands/run_report.cpp commands/analyze.cpp
               commands/campaign.cpp commands/bench.cpp commands/info.cpp)
target_link_libraries(rods PRIVATE rods_app CLI11::CLI11)
target_sources(rods PRIVATE isa_guard.cpp)
if(RODS_ISA_USED STREQUAL "avx2")
  set_source_files_properties(isa_guard.cpp PROPERTIES COMPILE_OPTIONS "-mno-avx"
                              COMPILE_DEFINITIONS RODS_BUILT_FOR_AVX2)
endif()
