# The library, one target per folder; the tree is the dependency graph:
#   core, kernels, robot <- pipeline        (geograsp_core: the method; Eigen only in its interface)
#   geograsp_core <- io                    (geograsp_io: PCD, PLY, LZF, JSON, settings files)
#   geograsp = core + io                   (what find_package(geograsp) users link)
#   geograsp <- render (cairo), shapes <- eval (truth scoring, batch summaries), shapes <- synth
# Public headers: include/geograsp (installed). Every other header is internal.
# One source file per stage; no printing, no exiting.

set(geograsp_warnings -Wall -Wextra -Wpedantic)
# -fno-math-errno: sqrt becomes one instruction the compiler can vectorize (the
# outlier filter's distance sums); nothing reads errno. -ffp-contract=off: no
# fused multiply-adds, so results do not depend on the target's instructions.
set(geograsp_math -fno-math-errno -ffp-contract=off)

function(geograsp_part target)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Position independent: a static archive can go into a shared object (a Python module, a ROS nodelet).
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE ${geograsp_warnings} ${geograsp_math})
endfunction()

# The method: the paper's stages (core/), the search structures under them
# (kernels/), hand and arm targets (robot/), and the function that runs them (pipeline/).
add_library(geograsp_core
  core/frames.cpp
  core/frame_check.cpp
  core/crop.cpp
  core/table.cpp
  core/clusters.cpp
  core/convex_split.cpp
  core/step_split.cpp
  core/flat_split.cpp
  core/footprints.cpp
  core/outliers.cpp
  core/geometry.cpp
  core/object_axis.cpp
  core/grasping_areas.cpp
  core/completion.cpp
  core/centre_line.cpp
  core/surface.cpp
  core/ranking.cpp
  kernels/spatial_grid.cpp
  kernels/kdtree.cpp
  kernels/view_knn.cpp
  kernels/ball_scan.cpp
  robot/profiles.cpp
  robot/hand_pose.cpp
  robot/hand_model.cpp
  robot/clearance.cpp
  robot/occlusion.cpp
  robot/arm.cpp
  pipeline/validate.cpp
  pipeline/settings_json.cpp
  pipeline/hand_targets.cpp
  pipeline/pick_order.cpp
  pipeline/pipeline.cpp
)
geograsp_part(geograsp_core)
# nlohmann-json privately (header only): the hand profiles are JSON documents.
target_link_libraries(geograsp_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
set_target_properties(geograsp_core PROPERTIES EXPORT_NAME core)
add_library(geograsp::core ALIAS geograsp_core)

# Reading clouds, writing results: PCD, PLY, LZF, the JSON document, settings files.
add_library(geograsp_io
  io/io.cpp
  io/output_file.cpp
  io/io_pcd.cpp
  io/lzf.cpp
  io/io_ply.cpp
  io/config.cpp
  io/json_output.cpp
  io/pointcloud2.cpp
  io/rosbag.cpp
)
geograsp_part(geograsp_io)
# lz4 and bz2 (liblz4-dev, libbz2-dev): the compressed chunks of ROS bags; by name, so that an
# installed static archive needs nothing but -llz4 -lbz2 from its users.
target_link_libraries(geograsp_io PUBLIC geograsp_core nlohmann_json::nlohmann_json PRIVATE liblzf::liblzf lz4 bz2)
set_target_properties(geograsp_io PROPERTIES EXPORT_NAME io)
add_library(geograsp::io ALIAS geograsp_io)

# What a user links: <geograsp/geograsp.hpp>.
add_library(geograsp INTERFACE)
target_link_libraries(geograsp INTERFACE geograsp_core geograsp_io)
add_library(geograsp::geograsp ALIAS geograsp)

# cluster.method = lccp: PCL's LCCP, the reference segmentation, in a target of
# its own so that the core needs no PCL. Built with the apps, the tests or the
# Python module when PCL's segmentation module is found (GEOGRASP_LCCP=OFF
# turns it off); not installed: the library alone never needs PCL. The tests and
# the Python module link it; the CLI loads it as a plugin (geograsp_lccp_plugin).
# Not under the sanitizers: Eigen stops taking malloc as aligned when it sees
# AddressSanitizer, so an instrumented binary allocates Eigen's aligned memory
# with an offset that PCL's uninstrumented libraries do not know; with the
# template instantiations the binary shares with PCL's libraries (a cloud's
# resize), PCL then frees what the binary allocated (ASan: bad-free, inside
# SupervoxelClustering). The Release suite runs it.
set(geograsp_lccp_default OFF)
if((GEOGRASP_BUILD_APPS OR GEOGRASP_BUILD_TESTS OR GEOGRASP_PYTHON) AND NOT (GEOGRASP_SANITIZE OR GEOGRASP_FUZZ))
  find_package(PCL 1.10 QUIET COMPONENTS common octree kdtree search segmentation)
  set(geograsp_lccp_default ${PCL_FOUND})
endif()
option(GEOGRASP_LCCP "Build geograsp_lccp (cluster.method=lccp through PCL's segmentation module)"
       ${geograsp_lccp_default})
if(GEOGRASP_LCCP)
  if(NOT PCL_FOUND)
    find_package(PCL 1.10 REQUIRED COMPONENTS common octree kdtree search segmentation)
  endif()
  add_library(geograsp_lccp lccp/lccp.cpp)
  geograsp_part(geograsp_lccp)
  # PCL's headers warn under -Wpedantic; they are PCL's.
  target_include_directories(geograsp_lccp SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(geograsp_lccp PUBLIC geograsp_core PRIVATE ${PCL_LIBRARIES})
  target_compile_definitions(geograsp_lccp INTERFACE GEOGRASP_HAS_LCCP=1)
  add_library(geograsp::lccp ALIAS geograsp_lccp)
  # The same for the CLI, which loads it only when cluster.method = lccp is asked for
  # (lib/lccp/plugin.cpp says why): build/lib/geograsp-lccp.so, beside the static libraries.
  add_library(geograsp_lccp_plugin MODULE lccp/plugin.cpp)
  geograsp_part(geograsp_lccp_plugin)
  target_link_libraries(geograsp_lccp_plugin PRIVATE geograsp_lccp)
  set_target_properties(geograsp_lccp_plugin PROPERTIES PREFIX "" OUTPUT_NAME geograsp-lccp
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
endif()

# Loading that plugin (no PCL here): the CLI and the Python module.
if(GEOGRASP_BUILD_APPS OR GEOGRASP_BUILD_TESTS OR GEOGRASP_PYTHON)
  add_library(geograsp_lccp_loader STATIC lccp/loader.cpp)
  geograsp_part(geograsp_lccp_loader)
  target_link_libraries(geograsp_lccp_loader PUBLIC geograsp_core PRIVATE ${CMAKE_DL_LIBS})
endif()

# The rest serves the apps and the tests only.
if(NOT (GEOGRASP_BUILD_APPS OR GEOGRASP_BUILD_TESTS OR GEOGRASP_FUZZ))
  return()
endif()

# The true shapes: boxes, cylinders, ellipsoids and meshes, ray casting and
# surface distance (the virtual camera, and the truth scorer's closing hand).
add_library(geograsp_shapes shapes/raycast.cpp shapes/mesh.cpp)
geograsp_part(geograsp_shapes)
target_link_libraries(geograsp_shapes PUBLIC geograsp)

# Evaluation: truth scoring (the hand closed on the true shape), batch summaries, golden comparison.
add_library(geograsp_eval eval/truth.cpp eval/batch.cpp eval/compare.cpp)
geograsp_part(geograsp_eval)
target_link_libraries(geograsp_eval PUBLIC geograsp geograsp_shapes)

# The data generator: Table 1's objects at rest on a table, seen by a noisy
# depth camera, with their truth files (geograsp-synth and the tests only).
add_library(geograsp_synth synth/objects.cpp)
geograsp_part(geograsp_synth)
target_link_libraries(geograsp_synth PUBLIC geograsp_shapes)

# Pictures (PNG via cairo, annotated PLY): the CLI's --render, --annotated-out
# and batch --report. Apart from the method so that the library needs no cairo.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
add_library(geograsp_render render/render.cpp render/annotated_ply.cpp)
geograsp_part(geograsp_render)
target_link_libraries(geograsp_render PUBLIC geograsp PRIVATE PkgConfig::CAIRO)
