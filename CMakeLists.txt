cmake_minimum_required(VERSION 3.16)
# C as well as CXX: Debian's PCL config pulls VTK, whose targets need MPI::MPI_C.
project(geograsp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Built as the top project: everything. Added with add_subdirectory: the library
# alone unless asked (the apps need CLI11, spdlog and cairo; the core does not).
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(geograsp_top ON)
else()
  set(geograsp_top OFF)
endif()
option(GEOGRASP_BUILD_APPS "Build geograsp-cli and geograsp-synth (need CLI11, spdlog, cairo)" ${geograsp_top})
option(GEOGRASP_BUILD_TESTS "Build the test suite (needs Catch2 and PCL; implies the apps)" ${geograsp_top})
option(GEOGRASP_INSTALL "Install rules for the library, its headers, CMake package and pkg-config file" ${geograsp_top})
option(GEOGRASP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

option(GEOGRASP_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang; implies the sanitizers)" OFF)

if(GEOGRASP_SANITIZE OR GEOGRASP_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GEOGRASP_FUZZ)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
  check_cxx_source_compiles("#include <cstdint>
    #include <cstddef>
    extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }" GEOGRASP_HAS_LIBFUZZER)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(NOT GEOGRASP_HAS_LIBFUZZER)
    message(FATAL_ERROR "GEOGRASP_FUZZ needs a compiler with -fsanitize=fuzzer (clang with libclang-rt-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(liblzf REQUIRED)

include(GNUInstallDirs)
add_subdirectory(lib)
if(GEOGRASP_BUILD_APPS OR GEOGRASP_BUILD_TESTS OR GEOGRASP_FUZZ)
  add_subdirectory(apps/geograsp-cli)
  add_subdirectory(apps/geograsp-synth)
endif()
if(GEOGRASP_INSTALL)
  include(cmake/install.cmake)
endif()

if(GEOGRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GEOGRASP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
