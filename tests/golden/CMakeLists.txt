# Golden frames of the demo scenes rendered by the real `gust run` on a real EGL context, their
# negative controls, the comparison itself, and `gust compare`. Label: golden.
find_package(tomlplusplus REQUIRED)
gust_add_test_executable(gust_golden_tests golden
  compare_cli_test.cpp
  golden_frame_test.cpp
  image_compare_test.cpp
  negative_control_test.cpp)
target_link_libraries(gust_golden_tests PRIVATE gust_game gust::render gust::scene
  tomlplusplus::tomlplusplus)
target_compile_definitions(gust_golden_tests PRIVATE
  GUST_EXE="$<TARGET_FILE:gust>"
  GUST_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  GUST_GOLDEN_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(gust_golden_tests gust)
