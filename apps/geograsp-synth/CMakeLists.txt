find_package(CLI11 REQUIRED)
add_executable(geograsp-synth main.cpp)
target_link_libraries(geograsp-synth PRIVATE geograsp_synth CLI11::CLI11)
target_compile_options(geograsp-synth PRIVATE -Wall -Wextra -Wpedantic)
