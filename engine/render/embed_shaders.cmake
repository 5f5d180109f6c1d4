# Turns GLSL files into one C++ header of string literals, so that the binary carries its
# shaders and runs from any directory. Run as a script at build time:
#
#   cmake -DOUTPUT=embedded_shaders.h -DSOURCE_DIR=<repo> -DINPUTS="shaders/a.vert|..." -P embed_shaders.cmake
#
# shaders/particle.vert becomes
#   inline constexpr ShaderSource kParticleVert{"shaders/particle.vert", R"gust_glsl(...)gust_glsl"};
set(delimiter "gust_glsl")
string(REPLACE "|" ";" INPUTS "${INPUTS}")
set(body "")
foreach(input IN LISTS INPUTS)
  file(READ "${SOURCE_DIR}/${input}" text)
  string(FIND "${text}" ")${delimiter}\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${input}: contains the raw-string delimiter )${delimiter}\"")
  endif()
  get_filename_component(file_name "${input}" NAME)
  string(REGEX MATCHALL "[A-Za-z0-9]+" words "${file_name}")
  set(identifier "k")
  foreach(word IN LISTS words)
    string(SUBSTRING "${word}" 0 1 first)
    string(SUBSTRING "${word}" 1 -1 rest)
    string(TOUPPER "${first}" first)
    string(APPEND identifier "${first}${rest}")
  endforeach()
  string(APPEND body
    "inline constexpr ShaderSource ${identifier}{\"${input}\", R\"${delimiter}(${text})${delimiter}\"};\n\n")
endforeach()
set(header "// Generated from shaders/ by engine/render/embed_shaders.cmake. Do not edit.
#pragma once

#include \"engine/render/gl_objects.h\"

namespace gust::render::shaders {

${body}}  // namespace gust::render::shaders
")
# Rewrite only on change, so that an unchanged shader recompiles nothing.
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
  if(old STREQUAL header)
    return()
  endif()
endif()
file(WRITE "${OUTPUT}" "${header}")
