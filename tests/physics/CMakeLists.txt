# The physics tests: one executable, every case registered with CTest under the label physics.
# They need no GL, no scene parser: gust::physics alone.
gust_add_test_executable(gust_physics_tests physics
  allocation_counter.cpp
  closed_form_test.cpp
  collider_test.cpp
  particle_collision_test.cpp
  particle_radius_test.cpp
  diagnostics_test.cpp
  emitter_test.cpp
  events_test.cpp
  force_test.cpp
  implicit_solver_test.cpp
  isa_test.cpp
  kernel_paths_test.cpp
  order_test.cpp
  positive_pow_test.cpp
  recurrence_test.cpp
  runtime_test.cpp
  solver_loop_test.cpp
  stability_test.cpp
  turbulence_test.cpp
  step_plan_test.cpp
  validate_test.cpp
  wall_test.cpp
)
target_link_libraries(gust_physics_tests PRIVATE gust::physics)
