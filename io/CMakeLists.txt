add_library(rods_io world_archive.cpp)
target_include_directories(rods_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rods_io PUBLIC rods_core cereal::cereal)
