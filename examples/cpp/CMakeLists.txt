# A program that uses an installed geograsp:
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=/where/geograsp/is/installed
cmake_minimum_required(VERSION 3.16)
project(geograsp_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(geograsp 0.1 REQUIRED)
add_executable(grasp_one grasp_one.cpp)
target_link_libraries(grasp_one PRIVATE geograsp::geograsp)
