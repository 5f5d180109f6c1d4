# Installs gust into a fresh prefix, then configures, builds and runs tests/consumer against it.
add_test(NAME install.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DGUST_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE=${PROJECT_SOURCE_DIR}/tests/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install.find_package_consumer PROPERTIES LABELS "install" RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "y=5\\.000000000000")
