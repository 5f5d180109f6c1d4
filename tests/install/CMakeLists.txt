# Installs gust into a fresh prefix (with a space in its name, then moved: relocatable), then
# configures, builds and runs tests/consumer against it.
# A sanitizer build's libraries need the sanitizer runtime in the consumer too.
set(gust_consumer_flags "")
if(GUST_SANITIZE)
  set(gust_consumer_flags "-fsanitize=address,undefined,float-divide-by-zero")
endif()
add_test(NAME install.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DGUST_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE=${PROJECT_SOURCE_DIR}/tests/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DGENERATOR=${CMAKE_GENERATOR}
    "-DCONSUMER_FLAGS=${gust_consumer_flags}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install.find_package_consumer PROPERTIES LABELS "install" RUN_SERIAL TRUE)
gust_test_properties(install.find_package_consumer)

# The same install, consumed through pkg-config (gust-physics.pc).
add_test(NAME install.pkg_config_consumer
  COMMAND ${CMAKE_COMMAND}
    -DGUST_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE=${PROJECT_SOURCE_DIR}/tests/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work-pkg-config
    -DCXX=${CMAKE_CXX_COMPILER}
    "-DCONSUMER_FLAGS=${gust_consumer_flags}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_pkg_config_consumer.cmake)
set_tests_properties(install.pkg_config_consumer PROPERTIES LABELS "install" RUN_SERIAL TRUE)
gust_test_properties(install.pkg_config_consumer)

# A game that vendors gust with add_subdirectory (tests/vendored). It compiles gust's libraries
# afresh (at -O0, about 3 minutes on 2 cores; through ccache, seconds, once the cache has them),
# so its time limit is longer than the others'. The sanitizer tree leaves it out: it checks the
# CMake, which scripts/test and scripts/test-physics-only check.
if(NOT GUST_SANITIZE)
  add_test(NAME install.add_subdirectory_game
    COMMAND ${CMAKE_COMMAND}
      -DGUST_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DGAME_SOURCE=${PROJECT_SOURCE_DIR}/tests/vendored
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work-vendored
      -DGENERATOR=${CMAKE_GENERATOR}
      -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
      -DRENDER=${GUST_BUILD_RENDER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_vendored.cmake)
  gust_test_properties(install.add_subdirectory_game)
  set(gust_vendored_timeout 1200)
  if(GUST_TEST_TIMEOUT GREATER gust_vendored_timeout)
    set(gust_vendored_timeout ${GUST_TEST_TIMEOUT})
  endif()
  set_tests_properties(install.add_subdirectory_game PROPERTIES LABELS "install"
    TIMEOUT ${gust_vendored_timeout})
endif()
