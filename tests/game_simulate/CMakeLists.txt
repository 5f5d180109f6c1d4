# `gust simulate` as real processes: the executable's path comes from $<TARGET_FILE:gust>.
if(TARGET gust)
  gust_add_test_executable(gust_simulate_tests game simulate_cli_test.cpp)
  target_compile_definitions(gust_simulate_tests PRIVATE
    GUST_EXE="$<TARGET_FILE:gust>"
    GUST_SIMULATE_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    GUST_SCENE_TEST_DIR="${PROJECT_SOURCE_DIR}/tests/scene")
  add_dependencies(gust_simulate_tests gust)
endif()
