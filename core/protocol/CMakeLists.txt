# The deposition protocol around the steppers: its loop, stop rule and guards (no files, no terminal).
add_library(rods_protocol deposition_loop.cpp deposition_guards.cpp stop_rule.cpp settlement.cpp)
target_include_directories(rods_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rods_protocol PUBLIC rods_core)
