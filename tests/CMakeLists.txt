find_package(Catch2 REQUIRED)
include(Catch)

# A helper: one Catch2 executable per module, every case registered with CTest and labelled.
function(gust_add_test_executable name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE Catch2::Catch2 $<BUILD_INTERFACE:gust_flags>)
  target_compile_definitions(${name} PRIVATE GUST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(${name} PROPERTIES LABELS ${label})
endfunction()

add_subdirectory(physics)
add_subdirectory(install)
