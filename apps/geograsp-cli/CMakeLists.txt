find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
add_executable(geograsp-cli main.cpp grasp.cpp config.cpp batch.cpp merge.cpp bench.cpp compare.cpp common.cpp summary.cpp report.cpp)
# The CLI is in the tree: it may use the internal headers (lib/eval, lib/render, ...).
target_include_directories(geograsp-cli PRIVATE ${PROJECT_SOURCE_DIR}/lib)
# Truth scoring needs the true shapes (geograsp_eval), not the generator: bench's scaling clouds come from
# geograsp-synth scaling.
target_link_libraries(geograsp-cli PRIVATE geograsp geograsp_render geograsp_eval CLI11::CLI11 spdlog::spdlog)
target_compile_options(geograsp-cli PRIVATE -Wall -Wextra -Wpedantic)
# cluster.method = lccp: the plugin, loaded only when asked for (lib/lccp/plugin.hpp), from
# ../lib beside this binary (GEOGRASP_LCCP_PLUGIN names another file).
target_link_libraries(geograsp-cli PRIVATE geograsp_lccp_loader)
if(TARGET geograsp_lccp_plugin)
  add_dependencies(geograsp-cli geograsp_lccp_plugin)
endif()
