# libFuzzer targets (GUST_FUZZ=ON, Clang only; scripts/fuzz configures, builds and runs them):
#   fuzz_scene     bytes as scene text -> the scene loader -> World<double> -> ten steps
#   fuzz_snapshot  bytes -> World::load_state on a world of a fixed scene -> a step
#   fuzz_png       bytes -> render::read_png, the reader behind `gust compare`
# The targets are built with -fsanitize=fuzzer,address,undefined; the gust libraries they link
# with -fsanitize=fuzzer-no-link,address,undefined (coverage without libFuzzer's main), both
# with -fno-sanitize-recover=all, so that any sanitizer report ends the run. Physics only: the
# PNG target compiles engine/render/png_io.cpp itself instead of linking gust::render and GL.
# make_snapshot_corpus writes real snapshots of the fuzz_snapshot scene (scripts/fuzz adds them
# to the seed corpus, so a change of the snapshot format still seeds the fuzzer well).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "GUST_FUZZ needs Clang and its libFuzzer (scripts/fuzz installs them)")
endif()

set(gust_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all
  -fno-omit-frame-pointer)
# At -O1 Clang cannot honour the kernels' vectorisation hints and says so at every loop.
set(gust_fuzz_quiet -Wno-pass-failed)
foreach(lib IN ITEMS gust_core gust_physics gust_scene)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${gust_fuzz_sanitizers}
    ${gust_fuzz_quiet})
endforeach()

function(gust_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${gust_fuzz_sanitizers} ${gust_fuzz_quiet})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:gust_flags>)
endfunction()

gust_fuzz_target(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE gust::scene gust::physics)
# fuzz_scene checks the depth bound of engine/scene/toml.h against the parsed tree.
find_package(tomlplusplus REQUIRED)
target_include_directories(fuzz_scene SYSTEM PRIVATE
  $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)

gust_fuzz_target(fuzz_snapshot fuzz_snapshot.cpp)
target_link_libraries(fuzz_snapshot PRIVATE gust::scene gust::physics)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GUST_FUZZ_DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_path(GUST_FUZZ_STB_INCLUDE_DIR stb/stb_image.h REQUIRED)
gust_fuzz_target(fuzz_png fuzz_png.cpp ${PROJECT_SOURCE_DIR}/engine/render/png_io.cpp)
target_include_directories(fuzz_png SYSTEM PRIVATE ${GUST_FUZZ_STB_INCLUDE_DIR})
target_link_libraries(fuzz_png PRIVATE gust::core PkgConfig::GUST_FUZZ_DEFLATE)

add_executable(make_snapshot_corpus make_snapshot_corpus.cpp)
target_compile_options(make_snapshot_corpus PRIVATE ${gust_fuzz_sanitizers} ${gust_fuzz_quiet})
target_link_options(make_snapshot_corpus PRIVATE -fsanitize=address,undefined)
target_include_directories(make_snapshot_corpus PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(make_snapshot_corpus PRIVATE gust::scene gust::physics
  $<BUILD_INTERFACE:gust_flags>)
