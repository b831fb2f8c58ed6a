# The README's example: a program built against the installed areagraph package.
cmake_minimum_required(VERSION 3.20)
project(areagraph_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(areagraph REQUIRED)
add_executable(print_areas main.cpp)
target_link_libraries(print_areas PRIVATE areagraph::core)
