find_package(CLI11 REQUIRED)
add_executable(gust main.cpp cmd_simulate.cpp)
target_link_libraries(gust PRIVATE gust::scene gust::physics CLI11::CLI11 $<BUILD_INTERFACE:gust_flags>)
install(TARGETS gust RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
