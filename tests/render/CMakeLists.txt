add_executable(gust_render_tests
  camera_test.cpp
  frame_writer_test.cpp
  gl_context_test.cpp
  png_io_test.cpp
  renderer_test.cpp
  video_writer_test.cpp)
# libdeflate checks the encoded PNGs' zlib streams strictly (png_io_test.cpp); libavformat and
# libavcodec decode the videos (tests/support/video_reader.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GUST_TEST_DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(GUST_TEST_LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
target_link_libraries(gust_render_tests PRIVATE gust::render gust_catch_main
  PkgConfig::GUST_TEST_DEFLATE PkgConfig::GUST_TEST_LIBAV $<BUILD_INTERFACE:gust_flags>)
if(GUST_WITH_SDL)
  target_compile_definitions(gust_render_tests PRIVATE GUST_WITH_SDL=1)
endif()
if(GUST_WITH_OSMESA)
  target_compile_definitions(gust_render_tests PRIVATE GUST_WITH_OSMESA=1)
endif()
# Under GUST_SANITIZE, leak checking is off for the cases that open an OSMesa or SDL context:
# those leak inside themselves (measured: OSMesaMakeCurrent's buffers are never freed, 640 B; a
# bare SDL_GL_CreateContext on the offscreen driver, 6.9 kB), with stacks LSan cannot always
# symbolise for a suppression. The option is appended to the ASAN_OPTIONS scripts/test-sanitize
# sets (the last setting of a flag wins), so its report path and exit code still hold; every
# other case (EGL, PNG, the frame writer) keeps leak checking, and AddressSanitizer and UBSan
# check every access in all of them.
catch_discover_tests(gust_render_tests TEST_SPEC "~[osmesa]~[sdl]"
  PROPERTIES LABELS render ${GUST_TEST_PROPERTIES})
if(GUST_SANITIZE)
  set(gust_render_test_env ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")
endif()
catch_discover_tests(gust_render_tests TEST_SPEC "[osmesa],[sdl]"
  PROPERTIES LABELS render ${GUST_TEST_PROPERTIES} ${gust_render_test_env})
