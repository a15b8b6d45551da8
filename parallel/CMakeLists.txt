add_library(rods_parallel band_layout.cpp graph_stepper.cpp)
target_include_directories(rods_parallel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rods_parallel PUBLIC rods_core TBB::tbb)
