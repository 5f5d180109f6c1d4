add_executable(gust_render_tests
  main.cpp
  camera_test.cpp
  frame_writer_test.cpp
  gl_context_test.cpp
  png_io_test.cpp
  renderer_test.cpp)
# libdeflate checks the encoded PNGs' zlib streams strictly (png_io_test.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GUST_TEST_DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
target_link_libraries(gust_render_tests PRIVATE gust::render Catch2::Catch2
  PkgConfig::GUST_TEST_DEFLATE $<BUILD_INTERFACE:gust_flags>)
if(GUST_WITH_SDL)
  target_compile_definitions(gust_render_tests PRIVATE GUST_WITH_SDL=1)
endif()
if(GUST_WITH_OSMESA)
  target_compile_definitions(gust_render_tests PRIVATE GUST_WITH_OSMESA=1)
endif()
catch_discover_tests(gust_render_tests PROPERTIES LABELS render)
