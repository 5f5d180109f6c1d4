add_executable(gust_core_tests main.cpp fixed_step_loop_test.cpp thread_pool_test.cpp)
target_link_libraries(gust_core_tests PRIVATE gust::core Catch2::Catch2
  $<BUILD_INTERFACE:gust_flags>)
catch_discover_tests(gust_core_tests PROPERTIES LABELS core)
