find_package(Catch2 REQUIRED)
include(Catch)

# Every CTest test has a time limit, so that a hung GL context or thread pool fails instead of
# stalling CI. The longest case takes about 35 s in Release on 2 cores; scripts/test-sanitize
# raises the limit for its slower build.
set(GUST_TEST_TIMEOUT 300 CACHE STRING "Seconds a single CTest test may run before it fails")

# The Catch2 main, compiled once for every test executable: a run whose only non-passes are
# GUST_SKIP cases exits with 77, which CTest reports as skipped (support/skip.h).
add_library(gust_catch_main STATIC support/catch_main.cpp)
target_link_libraries(gust_catch_main PUBLIC Catch2::Catch2 PRIVATE gust::physics
  $<BUILD_INTERFACE:gust_flags>)
target_include_directories(gust_catch_main PUBLIC ${PROJECT_SOURCE_DIR})
set(GUST_TEST_PROPERTIES TIMEOUT ${GUST_TEST_TIMEOUT} SKIP_RETURN_CODE 77)

# The properties every test gets; a test added with add_test calls this on itself.
function(gust_test_properties)
  set_tests_properties(${ARGN} PROPERTIES ${GUST_TEST_PROPERTIES})
endfunction()

# One Catch2 executable per module, every case registered with CTest, labelled, with the time
# limit and the skip code. Extra test properties: gust_add_test_executable(... PROPERTIES k v).
function(gust_add_test_executable name label)
  cmake_parse_arguments(PARSE_ARGV 2 ARG "" "" "PROPERTIES")
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE gust_catch_main $<BUILD_INTERFACE:gust_flags>)
  target_compile_definitions(${name} PRIVATE GUST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(${name}
    PROPERTIES LABELS ${label} ${GUST_TEST_PROPERTIES} ${ARG_PROPERTIES})
endfunction()

add_subdirectory(core)
add_subdirectory(physics)
add_subdirectory(scene)
add_subdirectory(determinism)
add_subdirectory(bench)
if(TARGET gust)
  add_subdirectory(game_simulate)
endif()
if(GUST_BUILD_RENDER)
  add_subdirectory(render)
  if(TARGET gust)
    add_subdirectory(game_run)
    add_subdirectory(golden)
  endif()
endif()
if(TARGET gust_python AND TARGET gust)
  add_subdirectory(python)
endif()
if(GUST_INSTALL)
  add_subdirectory(install)
endif()
