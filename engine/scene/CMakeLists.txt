# gust::scene: TOML scene files -> plain descriptions (physics, camera, look), every value
# located. toml++ is a private dependency: nothing in the public headers below needs it
# (toml_reader.h is internal to the library).
#
# Only the package's headers are used: toml_input.cpp compiles toml++'s implementation with
# the remedies for its 3.3 defects (toml.h). Linking tomlplusplus::tomlplusplus would bring in
# Debian's libtomlplusplus.so, which has them compiled in.
find_package(tomlplusplus REQUIRED)

add_library(gust_scene STATIC
  closest_match.cpp
  diagnostic.cpp
  scene_loader.cpp
  scene_writer.cpp
  stiff_spring_check.cpp
  table_source.cpp
  toml_input.cpp
  toml_reader.cpp
)
add_library(gust::scene ALIAS gust_scene)
set_target_properties(gust_scene PROPERTIES EXPORT_NAME scene)
target_include_directories(gust_scene PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(gust_scene SYSTEM PRIVATE
  $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(gust_scene
  PUBLIC gust::physics
  PRIVATE $<BUILD_INTERFACE:gust_flags>)
