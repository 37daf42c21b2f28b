cmake_minimum_required(VERSION 3.16)
# C as well as CXX: Debian's PCL config pulls VTK, whose targets need MPI::MPI_C.
project(geograsp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GEOGRASP_BUILD_TESTS "Build the test suite (needs Catch2 and PCL)" ON)
option(GEOGRASP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(GEOGRASP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(liblzf REQUIRED)

add_subdirectory(lib)
add_subdirectory(apps/geograsp-cli)
add_subdirectory(apps/geograsp-synth)

if(GEOGRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
