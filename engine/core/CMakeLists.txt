find_package(Threads REQUIRED)
add_library(gust_core STATIC fp_env.cpp fixed_step_loop.cpp thread_pool.cpp)
add_library(gust::core ALIAS gust_core)
set_target_properties(gust_core PROPERTIES EXPORT_NAME core)
target_include_directories(gust_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/gust>)
target_compile_features(gust_core PUBLIC cxx_std_20)
target_link_libraries(gust_core PUBLIC Threads::Threads PRIVATE $<BUILD_INTERFACE:gust_flags>)
