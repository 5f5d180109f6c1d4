# gust::scene: TOML scene files -> plain descriptions (physics, camera, look), every value
# located. toml++ is a private dependency: nothing in the public headers below needs it
# (toml_reader.h is internal to the library).
find_package(tomlplusplus REQUIRED)

add_library(gust_scene STATIC
  closest_match.cpp
  diagnostic.cpp
  scene_loader.cpp
  scene_writer.cpp
  stiff_spring_check.cpp
  table_source.cpp
  toml_reader.cpp
)
add_library(gust::scene ALIAS gust_scene)
set_target_properties(gust_scene PROPERTIES EXPORT_NAME scene)
target_include_directories(gust_scene PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gust_scene
  PUBLIC gust::physics
  PRIVATE tomlplusplus::tomlplusplus $<BUILD_INTERFACE:gust_flags>)
