# libFuzzer targets (GUST_FUZZ=ON, with Clang and GUST_SANITIZE; scripts/fuzz builds and runs
# them in the tree of scripts/test-sanitize, configured by scripts/lib/sanitize.sh):
#   fuzz_scene     bytes as scene text -> the scene loader -> World<double> -> ten steps
#   fuzz_snapshot  bytes -> World::load_state on a world of a fixed scene -> a step
#   fuzz_png       bytes -> render::read_png, the reader behind `gust compare`
# Everything has gust_flags' ASan and UBSan with -fno-sanitize-recover=all, so that any report
# ends the run; the targets add -fsanitize=fuzzer, the libraries' sources -fsanitize=fuzzer-no-link
# (coverage without libFuzzer's main). The PNG target compiles engine/render/png_io.cpp itself
# instead of linking gust::render and GL.
# make_snapshot_corpus writes real snapshots of the fuzz_snapshot scene (scripts/fuzz adds them
# to the seed corpus, so a change of the snapshot format still seeds the fuzzer well).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT GUST_SANITIZE)
  message(FATAL_ERROR "GUST_FUZZ needs Clang and GUST_SANITIZE=ON (scripts/lib/sanitize.sh "
    "configures the tree scripts/test-sanitize and scripts/fuzz share)")
endif()

# Coverage for libFuzzer in the libraries' own sources, except the generated kernel units
# (engine/physics/CMakeLists.txt): the same tree runs the whole suite under the sanitizers, whose
# long runs are in those kernels, and the plan that picks a kernel is instrumented.
foreach(lib IN ITEMS gust_core gust_physics gust_scene)
  get_target_property(sources ${lib} SOURCES)
  get_target_property(dir ${lib} SOURCE_DIR)
  list(FILTER sources EXCLUDE REGEX "/kernels/world_[a-z]+_[A-Za-z0-9]+_(float|double)\\.cpp$")
  list(TRANSFORM sources PREPEND "${dir}/" REGEX "^[^/]")
  set_source_files_properties(${sources} TARGET_DIRECTORY ${lib} PROPERTIES
    COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endforeach()

# The sanitizers come from gust_flags (GUST_SANITIZE).
function(gust_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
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
target_include_directories(make_snapshot_corpus PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(make_snapshot_corpus PRIVATE gust::scene gust::physics
  $<BUILD_INTERFACE:gust_flags>)
