find_package(Threads REQUIRED)
add_library(gust_core STATIC fp_env.cpp fixed_step_loop.cpp thread_pool.cpp)
add_library(gust::core ALIAS gust_core)
set_target_properties(gust_core PROPERTIES EXPORT_NAME core)
# Public headers are <gust/...> (include/gust/, the only ones installed); in-tree code also
# reaches the internal ones by their repository path ("engine/core/hash.h").
target_include_directories(gust_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(gust_core PUBLIC cxx_std_20)
target_link_libraries(gust_core PUBLIC Threads::Threads PRIVATE $<BUILD_INTERFACE:gust_flags>)
