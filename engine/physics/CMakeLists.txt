# gust::physics links gust::core only: no parser, and never a GL, EGL or SDL header.
add_library(gust_physics STATIC
  integrator.cpp
  step_plan.cpp
  world.cpp
  world_generic.cpp
  world_generic_euler.cpp
  world_generic_midpoint.cpp
  world_generic_rk4.cpp
  world_fused.cpp
  world_fused_symplectic_euler.cpp
  world_fused_verlet.cpp
  world_fused_boris.cpp
  world_implicit.cpp
  emitter.cpp
  world_emit.cpp
  world_snapshot.cpp
  events.cpp
  world_validate.cpp
)
add_library(gust::physics ALIAS gust_physics)
set_target_properties(gust_physics PROPERTIES EXPORT_NAME physics)
target_include_directories(gust_physics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gust_physics PUBLIC gust::core PRIVATE $<BUILD_INTERFACE:gust_flags>)
