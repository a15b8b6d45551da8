# Unit and physics tests (Catch2 v2). Each test file is its own executable so that ctest can run
# them in parallel and a sanitizer build can run the same set.
find_package(Catch2 REQUIRED)
add_library(rods_test_main STATIC test_main.cpp)
target_link_libraries(rods_test_main PUBLIC Catch2::Catch2)

set(RODS_TESTS test_shape test_contact_geometry test_integrator test_broadphase test_collisions
    test_static_contacts test_dynamics)
set(RODS_PARALLEL_TESTS test_graph_stepper)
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
