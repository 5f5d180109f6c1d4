# Installs gust into a fresh prefix, then configures, builds and runs tests/consumer against it.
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
