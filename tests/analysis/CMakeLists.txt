# Tests of the analysis kernels against answers derived by hand (docs/analysis.md).
set(RODS_ANALYSIS_TESTS test_clipped_area test_density_profile test_orientation
    test_orientation_correlation test_particle_stress test_rve_stress test_janssen_fit
    test_coarse_grained_stress test_load_profile test_analyze)
foreach(t ${RODS_ANALYSIS_TESTS})
  add_executable(analysis_${t} ${t}.cpp)
  target_link_libraries(analysis_${t} PRIVATE rods_analysis rods_test_main)
  add_test(NAME analysis_${t} COMMAND analysis_${t})
endforeach()
