# gust::render: GL contexts, shaders, drawing, frame capture and PNG writing.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(GUST_EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(GUST_DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_path(GUST_STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED)
find_package(SDL2 QUIET)

option(GUST_WITH_SDL "Build the SDL2 window backend" ${SDL2_FOUND})
# OSMesa is loaded with dlopen at run time, so building it needs neither headers nor library.
option(GUST_WITH_OSMESA "Build the OSMesa backend (loaded at run time)" ON)
if(GUST_WITH_SDL AND NOT SDL2_FOUND)
  message(FATAL_ERROR "GUST_WITH_SDL is ON but SDL2 was not found (Debian: libsdl2-dev)")
endif()

# Shaders, embedded as string literals (embed_shaders.cmake).
set(gust_shader_files
  shaders/line.frag
  shaders/line.vert
  shaders/particle.frag
  shaders/particle.vert
  shaders/plane.frag
  shaders/plane.vert)
set(gust_shader_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gust_shader_header ${gust_shader_dir}/gust_generated/embedded_shaders.h)
list(TRANSFORM gust_shader_files PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE gust_shader_paths)
# A list cannot cross the command line with its semicolons; embed_shaders.cmake splits on "|".
list(JOIN gust_shader_files "|" gust_shader_arg)
add_custom_command(
  OUTPUT ${gust_shader_header}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${gust_shader_header} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          "-DINPUTS=${gust_shader_arg}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${gust_shader_paths} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)

add_library(gust_render STATIC
  camera.cpp
  frame_writer.cpp
  gl_api.cpp
  gl_context.cpp
  gl_context_egl.cpp
  gl_context_osmesa.cpp
  gl_context_sdl.cpp
  gl_objects.cpp
  png_io.cpp
  renderer.cpp
  ${gust_shader_header})
add_library(gust::render ALIAS gust_render)
set_target_properties(gust_render PROPERTIES EXPORT_NAME render)
target_include_directories(gust_render
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/gust>
  PRIVATE
    ${gust_shader_dir})
target_include_directories(gust_render SYSTEM PRIVATE ${GUST_STB_INCLUDE_DIR})
target_compile_features(gust_render PUBLIC cxx_std_20)
target_link_libraries(gust_render
  PUBLIC gust::core
  PRIVATE
    PkgConfig::GUST_EPOXY
    PkgConfig::GUST_DEFLATE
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
