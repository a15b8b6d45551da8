# Unit and physics tests (Catch2 v2). Each test file is its own executable so that ctest can run
# them in parallel and a sanitizer build can run the same set.
find_package(Catch2 REQUIRED)
add_library(rods_test_main STATIC test_main.cpp)
target_link_libraries(rods_test_main PUBLIC Catch2::Catch2)

set(RODS_TESTS test_shape test_contact_geometry test_integrator test_broadphase test_collisions
    test_static_contacts test_dynamics test_contact_laws test_energy test_feeder test_in_flight
    test_random_pile test_contact_rewrite test_contact_law_lanes)
set(RODS_PARALLEL_TESTS test_graph_stepper)
set(RODS_APP_TESTS test_deposition test_checkpoint test_stability test_analyze_run test_campaign
    test_slurm_launcher test_campaign_status test_campaign_run test_scaling_bench
    test_averaged_packing test_durable_writes test_settled_bed)
foreach(t ${RODS_TESTS})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE rods_core rods_test_main)
  add_test(NAME ${t} COMMAND ${t})
endforeach()
foreach(t ${RODS_PARALLEL_TESTS})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE rods_parallel rods_test_main)
  add_test(NAME ${t} COMMAND ${t})
endforeach()

# The protocols (the deposition loop with a recording observer, the averaging): core only.
add_executable(test_deposition_loop test_deposition_loop.cpp)
target_link_libraries(test_deposition_loop PRIVATE rods_protocol rods_test_main)
add_test(NAME test_deposition_loop COMMAND test_deposition_loop)
add_executable(test_averaging_protocol test_averaging_protocol.cpp)
target_link_libraries(test_averaging_protocol PRIVATE rods_protocol rods_test_main)
add_test(NAME test_averaging_protocol COMMAND test_averaging_protocol)

# io on its own: scene files and the typed scene.
add_executable(test_scene_config test_scene_config.cpp)
target_link_libraries(test_scene_config PRIVATE rods_io rods_test_main)
add_test(NAME test_scene_config COMMAND test_scene_config)
add_executable(test_scene_spec test_scene_spec.cpp)
target_link_libraries(test_scene_spec PRIVATE rods_io rods_test_main)
add_test(NAME test_scene_spec COMMAND test_scene_spec)
add_executable(test_picture_xdmf test_picture_xdmf.cpp)
target_link_libraries(test_picture_xdmf PRIVATE rods_io rods_test_main)
add_test(NAME test_picture_xdmf COMMAND test_picture_xdmf)
add_executable(test_view_geometry test_view_geometry.cpp)
target_link_libraries(test_view_geometry PRIVATE rods_io rods_test_main)
add_test(NAME test_view_geometry COMMAND test_view_geometry)
add_executable(test_run_file_final test_run_file_final.cpp)
target_link_libraries(test_run_file_final PRIVATE rods_io rods_test_main)
add_test(NAME test_run_file_final COMMAND test_run_file_final)
foreach(t ${RODS_APP_TESTS})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE rods_app rods_test_main)
  add_test(NAME ${t} COMMAND ${t})
endforeach()
target_compile_definitions(test_stability PRIVATE RODS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_definitions(test_campaign PRIVATE RODS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The program end to end, and its run file read back with h5py (Debian's python3-h5py).
add_test(NAME rods_cli_tiny_run
         COMMAND ${CMAKE_COMMAND} -DRODS=$<TARGET_FILE:rods> -DSRC=${CMAKE_SOURCE_DIR}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli-run -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)

# Tests of the analysis kernels.
add_subdirectory(analysis)

# Interrupted and killed runs resumed in new processes (h5py compares the output files).
add_test(NAME rods_cli_resume
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_resume.py $<TARGET_FILE:rods>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/pile.toml ${CMAKE_CURRENT_BINARY_DIR}/cli-resume)

# The run file's names agree in io/run_schema.hpp and apps/figures/run_schema.py.
add_test(NAME run_schema_names
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_run_schema.py ${CMAKE_SOURCE_DIR})

# The figure scripts on synthetic run files.
add_subdirectory(figures)

# Nothing lost: two writers on one folder, refusals, kills during analyze, full disks, messages.
add_test(NAME rods_cli_data_safety
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_data_safety.py $<TARGET_FILE:rods>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/pile.toml ${CMAKE_CURRENT_BINARY_DIR}/cli-data-safety)

# A deposition ends only when it has settled: rods from the top of a tall box (rods 0.6.0).
add_test(NAME rods_cli_settle
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_settle.py $<TARGET_FILE:rods>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tall_box.toml ${CMAKE_CURRENT_BINARY_DIR}/cli-settle)

# rods bench end to end on a tiny bed: its table and JSON.
add_test(NAME rods_cli_bench
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_bench.py $<TARGET_FILE:rods>
                 ${CMAKE_CURRENT_BINARY_DIR}/cli-bench)

# Compact results for the repository (apps/figures/export_results.py) from a real tiny run.
add_test(NAME rods_cli_export
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_export.py $<TARGET_FILE:rods>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/pile.toml ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-export)

# run.xmf in a real ParaView and the deposition movie, on a tiny run (each skips, exit 77, when
# paraview/python3-paraview/xvfb or ffmpeg are missing).
add_test(NAME rods_paraview_view
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_paraview_view.py $<TARGET_FILE:rods>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny.toml ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-paraview)
add_test(NAME rods_movie
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_movie.py $<TARGET_FILE:rods>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny.toml ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-movie)
set_tests_properties(rods_paraview_view rods_movie PROPERTIES SKIP_RETURN_CODE 77)
# rods campaign on a real one-node Slurm cluster started by the test (root; Debian's slurmctld,
# slurmd, slurm-client and munge): a task requeued mid-run ends as the local campaign's run.
add_test(NAME rods_cli_slurm
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_slurm.py $<TARGET_FILE:rods>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/campaign_tiny.toml ${CMAKE_CURRENT_BINARY_DIR}/cli-slurm)
set_tests_properties(rods_cli_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1200)
