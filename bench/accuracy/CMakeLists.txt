# The accuracy-versus-run-time study of the integrators (issue 7); see docs/accuracy.md.
add_executable(rods_accuracy rods_accuracy.cpp)
target_link_libraries(rods_accuracy PRIVATE rods_core)
