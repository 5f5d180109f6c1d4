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
# Under GUST_SANITIZE, leak checking is off for these tests only: Mesa and SDL leak inside
# themselves (measured: OSMesaMakeCurrent's buffers are never freed, 640 B; a bare
# SDL_GL_CreateContext on the offscreen driver, 6.9 kB), with stacks LSan cannot always
# symbolise for a suppression. AddressSanitizer and UBSan still check every access.
if(GUST_SANITIZE)
  set(gust_render_test_env ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
catch_discover_tests(gust_render_tests PROPERTIES LABELS render ${gust_render_test_env})
