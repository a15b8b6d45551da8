add_library(rods_app deposition_run.cpp analyze_run.cpp)
target_include_directories(rods_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rods_app PUBLIC rods_parallel rods_io rods_analysis)

add_executable(rods rods.cpp)
target_link_libraries(rods PRIVATE rods_app CLI11::CLI11)
