# The protocols around the steppers: the deposition loop with its stop rule and guards, and the
# time averaging of a final state (no files, no terminal, no threads of their own).
add_library(rods_protocol deposition_loop.cpp deposition_guards.cpp stop_rule.cpp settlement.cpp averaging.cpp)
target_include_directories(rods_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rods_protocol PUBLIC rods_core rods_analysis)
