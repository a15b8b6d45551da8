add_library(rods_io durable_file.cpp run_lock.cpp checkpoint.cpp world_archive.cpp packing_svg.cpp xdmf_writer.cpp core_geometry.cpp contact_network.cpp hdf5_file.cpp run_file.cpp scene_config.cpp scene_spec.cpp campaign_spec.cpp analysis_record.cpp)
# The version, from project(VERSION), as a header in the build tree.
configure_file(rods_version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/rods_version.hpp @ONLY)
target_include_directories(rods_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(rods_io PUBLIC rods_core rods_protocol cereal::cereal tomlplusplus::tomlplusplus hdf5::hdf5)
target_include_directories(rods_io PUBLIC ${HDF5_INCLUDE_DIRS})
