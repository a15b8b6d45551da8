# Analysis kernels of the paper's measurements on a settled packing (docs/analysis.md).
add_library(rods_analysis
  packing.cpp clipped_area.cpp density_profile.cpp angles.cpp orientation.cpp
  orientation_correlation.cpp particle_stress.cpp rve_stress.cpp janssen_fit.cpp
  coarse_grained_stress.cpp load_profile.cpp analyze.cpp)
target_include_directories(rods_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rods_analysis PUBLIC rods_core)
