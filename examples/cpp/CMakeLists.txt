# A program that uses an installed geograsp:
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=/where/geograsp/is/installed
cmake_minimum_required(VERSION 3.16)
project(geograsp_example LANGUAGES C CXX)  # C: Debian's PCL config pulls VTK, whose MPI targets need it
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(geograsp 0.1 REQUIRED)
add_executable(grasp_one grasp_one.cpp)
target_link_libraries(grasp_one PRIVATE geograsp::geograsp)

# With PCL (optional): the cloud loaded by PCL, handed over by <geograsp/pcl.hpp>.
find_package(PCL 1.10 QUIET COMPONENTS common io)
if(PCL_FOUND)
  add_executable(grasp_pcl grasp_pcl.cpp)
  target_include_directories(grasp_pcl PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(grasp_pcl PRIVATE geograsp::geograsp ${PCL_LIBRARIES})
endif()
