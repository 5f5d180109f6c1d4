# `gust run` as real processes on a real EGL context: the executable from $<TARGET_FILE:gust>;
# and the fireworks game in process (game/fireworks.h, through gust_game).
gust_add_test_executable(gust_run_tests game run_cli_test.cpp run_video_test.cpp
  particle_view_test.cpp
  fireworks_test.cpp)
find_package(nlohmann_json 3.10 REQUIRED)  # reads what --stats writes
# Decodes what --video writes (tests/support/video_reader.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GUST_TEST_LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
target_link_libraries(gust_run_tests PRIVATE gust_game gust::render nlohmann_json::nlohmann_json
  PkgConfig::GUST_TEST_LIBAV)
target_compile_definitions(gust_run_tests PRIVATE GUST_EXE="$<TARGET_FILE:gust>")
add_dependencies(gust_run_tests gust)
