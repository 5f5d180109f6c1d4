find_package(CLI11 REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/GustEmbed.cmake)

# The demo scenes: every .toml file of assets/scenes/, so that a new one is a demo (and gets its
# golden frame and hash tests, which enumerate the demos) without a list to keep; and every
# .png there, the textures they name, carried as bytes. CONFIGURE_DEPENDS: a file added or
# removed re-runs CMake at the next build.
file(GLOB gust_demo_scenes RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/assets/scenes/*.toml)
file(GLOB gust_demo_files RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/assets/scenes/*.png)

# The game glue: demo scenes and, with the renderer, the World -> draw-call adapter.
add_library(gust_game STATIC demo_scenes.cpp fireworks.cpp)
gust_embed_text(gust_game gust_demo_scenes.h gust::game::embedded FILES ${gust_demo_scenes})
gust_embed_bytes(gust_game gust_demo_files.h gust::game::embedded_files FILES ${gust_demo_files})
target_link_libraries(gust_game PUBLIC gust::scene gust::physics PRIVATE $<BUILD_INTERFACE:gust_flags>)

add_executable(gust main.cpp cmd_simulate.cpp)
target_sources(gust PRIVATE cmd_bench.cpp)
target_link_libraries(gust PRIVATE gust::bench)
target_link_libraries(gust PRIVATE gust_game gust::scene gust::physics CLI11::CLI11
  $<BUILD_INTERFACE:gust_flags>)
if(GUST_BUILD_RENDER)
  target_sources(gust_game PRIVATE particle_view.cpp fireworks_view.cpp scene_frame.cpp)
  target_link_libraries(gust_game PUBLIC gust::render)
  target_sources(gust PRIVATE cmd_run.cpp)
  find_package(nlohmann_json 3.10 REQUIRED)  # the --stats document
  target_link_libraries(gust PRIVATE nlohmann_json::nlohmann_json)
  target_sources(gust PRIVATE cmd_compare.cpp)
  target_compile_definitions(gust PRIVATE GUST_WITH_RENDER=1)
endif()
install(TARGETS gust RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
