gust_add_test_executable(gust_scene_tests scene
  closest_match_test.cpp
  demo_look_test.cpp
  bad_scene_test.cpp
  good_scene_test.cpp
  round_trip_test.cpp
  scene_files_test.cpp
  stiff_spring_test.cpp
  toml_defect_test.cpp
  validate_location_test.cpp)
target_link_libraries(gust_scene_tests PRIVATE gust::scene)
target_compile_definitions(gust_scene_tests PRIVATE
  GUST_SCENE_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
