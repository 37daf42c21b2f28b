# The method as a library: one source file per stage, no printing, no exiting.
add_library(geograsp
  src/io.cpp
  src/output_file.cpp
  src/io_pcd.cpp
  src/lzf.cpp
  src/io_ply.cpp
  src/config.cpp
  src/frames.cpp
  src/geometry.cpp
  src/spatial_grid.cpp
  src/kdtree.cpp
  src/view_knn.cpp
  src/ball_scan.cpp
  src/crop.cpp
  src/table.cpp
  src/clusters.cpp
  src/outliers.cpp
  src/object_axis.cpp
  src/grasping_areas.cpp
  src/completion.cpp
  src/centre_line.cpp
  src/surface.cpp
  src/ranking.cpp
  src/profiles.cpp
  src/hand_pose.cpp
  src/arm.cpp
  src/pipeline.cpp
  src/json_output.cpp
  src/batch.cpp
)
add_library(geograsp::geograsp ALIAS geograsp)
target_include_directories(geograsp PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(geograsp PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE liblzf::liblzf)
# Position independent: the static library can go into a shared object (a Python module, a ROS nodelet).
set_target_properties(geograsp PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(geograsp PRIVATE -Wall -Wextra -Wpedantic)
# -fno-math-errno: sqrt becomes one instruction the compiler can vectorize (the
# outlier filter's distance sums); nothing reads errno. -ffp-contract=off: no
# fused multiply-adds, so results do not depend on the target's instructions.
target_compile_options(geograsp PRIVATE -fno-math-errno -ffp-contract=off)

# The rest serves the apps and the tests only.
if(NOT (GEOGRASP_BUILD_APPS OR GEOGRASP_BUILD_TESTS OR GEOGRASP_FUZZ))
  return()
endif()

# Virtual depth camera over simple shapes: clouds with a known answer for the
# tests (and the bundled object set).
add_library(geograsp_synth src/synth/raycast.cpp src/synth/mesh.cpp src/synth/objects.cpp src/truth.cpp)
target_link_libraries(geograsp_synth PUBLIC geograsp)
target_compile_options(geograsp_synth PRIVATE -Wall -Wextra -Wpedantic)

# Pictures (PNG via cairo, annotated PLY): the CLI's --render, --annotated-out
# and batch --report. Apart from the method so that the library needs no cairo.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
add_library(geograsp_render src/render.cpp src/annotated_ply.cpp)
target_link_libraries(geograsp_render PUBLIC geograsp PRIVATE PkgConfig::CAIRO)
target_compile_options(geograsp_render PRIVATE -Wall -Wextra -Wpedantic)
