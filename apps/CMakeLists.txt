add_executable(rods rods.cpp)
target_link_libraries(rods PRIVATE rods_core CLI11::CLI11)
