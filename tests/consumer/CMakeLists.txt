# A tiny game that embeds gust's physics from an installed tree (tests/install runs it).
cmake_minimum_required(VERSION 3.25)
project(gust_consumer CXX)
find_package(gust REQUIRED COMPONENTS physics)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gust::physics)
