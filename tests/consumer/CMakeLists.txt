# A minimal downstream project: find the installed hexdual and use hexdual::core.
cmake_minimum_required(VERSION 3.25)
project(hexdual_consumer LANGUAGES CXX)
find_package(hexdual 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hexdual::core)
