# gust::render: GL contexts, shaders, drawing, frame capture, PNG writing and video encoding.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(GUST_EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(GUST_DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
# gust run --video (video_writer.cpp). Debian: libavcodec-dev libavformat-dev libavutil-dev
# libswscale-dev; its libavcodec has libx264.
pkg_check_modules(GUST_LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_path(GUST_STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED)
find_package(SDL2 QUIET)

option(GUST_WITH_SDL "Build the SDL2 window backend" ${SDL2_FOUND})
# OSMesa is loaded with dlopen at run time, so building it needs neither headers nor library.
option(GUST_WITH_OSMESA "Build the OSMesa backend (loaded at run time)" ON)
if(GUST_WITH_SDL AND NOT SDL2_FOUND)
  message(FATAL_ERROR "GUST_WITH_SDL is ON but SDL2 was not found (Debian: libsdl2-dev)")
endif()

add_library(gust_render STATIC
  camera.cpp
  contact_sheet.cpp
  frame_writer.cpp
  gl_api.cpp
  gl_context.cpp
  gl_context_egl.cpp
  gl_context_osmesa.cpp
  gl_context_sdl.cpp
  gl_objects.cpp
  image_compare.cpp
  png_io.cpp
  renderer.cpp
  video_writer.cpp)
add_library(gust::render ALIAS gust_render)
set_target_properties(gust_render PROPERTIES EXPORT_NAME render)
target_include_directories(gust_render
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/gust>)
target_include_directories(gust_render SYSTEM PRIVATE ${GUST_STB_INCLUDE_DIR})
# The GLSL sources, embedded (cmake/GustEmbed.cmake) so that the binary runs from any directory.
include(${PROJECT_SOURCE_DIR}/cmake/GustEmbed.cmake)
gust_embed_text(gust_render gust_shaders.h gust::render::shaders FILES
  shaders/line.frag shaders/line.vert shaders/particle.frag shaders/particle.vert
  shaders/plane.frag shaders/plane.vert)
target_compile_features(gust_render PUBLIC cxx_std_20)
target_link_libraries(gust_render
  PUBLIC gust::core
  PRIVATE
    PkgConfig::GUST_EPOXY
    PkgConfig::GUST_DEFLATE
    PkgConfig::GUST_LIBAV
    Threads::Threads
    ${CMAKE_DL_LIBS}
    $<BUILD_INTERFACE:gust_flags>)
if(GUST_WITH_SDL)
  target_link_libraries(gust_render PRIVATE SDL2::SDL2)
  target_compile_definitions(gust_render PRIVATE GUST_WITH_SDL=1)
endif()
if(GUST_WITH_OSMESA)
  target_compile_definitions(gust_render PRIVATE GUST_WITH_OSMESA=1)
endif()
