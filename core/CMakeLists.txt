add_library(rods_core
  shape.cpp particles.cpp integrator.cpp world.cpp broadphase.cpp step_kernels.cpp contact_rewrite.cpp
  serial_stepper.cpp state_hash.cpp drop_scene.cpp packed_bed.cpp random_pile.cpp feeder.cpp stability.cpp
  energy.cpp in_flight.cpp)
target_include_directories(rods_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rods_core PUBLIC Eigen3::Eigen)

# Analysis kernels of the paper's measurements (issue 6).
add_subdirectory(analysis)

# The deposition protocol (its loop, stop rule, guards).
add_subdirectory(protocol)
