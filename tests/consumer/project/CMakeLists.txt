# Someone else's project using an installed trav.
cmake_minimum_required(VERSION 3.16)
project(trav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(trav 0.1 REQUIRED)
add_executable(trav_consumer main.cpp)
target_link_libraries(trav_consumer PRIVATE trav::plugin trav::planners)
