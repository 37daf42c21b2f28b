find_package(Catch2 2 REQUIRED)
# PCL is the oracle: our readers and stages are checked against PCL's own.
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters search kdtree segmentation sample_consensus features)
include(Catch)

add_executable(geograsp_tests
  main.cpp
  # tests/<part> mirrors lib/<part>
  core/test_stages.cpp
  core/test_ranking.cpp
  core/test_known_answer.cpp
  core/test_centre_line.cpp
  core/test_completion.cpp
  core/test_convex_split.cpp
  core/test_footprints.cpp
  core/test_frame_check.cpp
  robot/test_arm.cpp
  robot/test_hand.cpp
  robot/test_clearance.cpp
  robot/test_occlusion.cpp
  pipeline/test_real.cpp
  pipeline/test_golden.cpp
  pipeline/test_cluster_methods.cpp
  pipeline/test_clutter.cpp
  io/test_io.cpp
  io/test_config.cpp
  io/test_output_paths.cpp
  io/test_fuzz_corpus.cpp
  io/test_pcl_adapter.cpp
  io/test_rosbag.cpp
  eval/test_truth.cpp
  eval/test_batch.cpp
  eval/test_compare.cpp
  render/test_render.cpp
  synth/test_synth.cpp
  cli/test_cli.cpp
  ros/test_worker.cpp
  fuzz/targets.cpp
)
target_link_libraries(geograsp_tests PRIVATE geograsp geograsp_ros_core geograsp_render geograsp_eval geograsp_synth Catch2::Catch2 liblzf::liblzf ${PCL_LIBRARIES}
  PkgConfig::CAIRO)  # the render tests decode PNGs with cairo's reader
target_include_directories(geograsp_tests PRIVATE ${PCL_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/lib)  # internal headers (the stages, search structures) are tested too
target_compile_definitions(geograsp_tests PRIVATE
  GEOGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GEOGRASP_CLI="$<TARGET_FILE:geograsp-cli>"
  GEOGRASP_SYNTH="$<TARGET_FILE:geograsp-synth>"
  # The generator's byte-for-byte check: every object cloud, or every 8th under the sanitizers.
  GEOGRASP_SYNTH_EVERY=$<IF:$<BOOL:${GEOGRASP_SANITIZE}>,8,1>)
add_dependencies(geograsp_tests geograsp-cli geograsp-synth)
if(TARGET geograsp_lccp)  # cluster.method=lccp (not in the sanitizer build: lib/CMakeLists.txt)
  target_link_libraries(geograsp_tests PRIVATE geograsp_lccp)
endif()
# -w NoTests: a ctest entry that matches no test case fails (exit 2) instead of passing having run nothing
# (a ';' in a test's name splits it, as a CMake list, into names that match none).
catch_discover_tests(geograsp_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  EXTRA_ARGS -w NoTests
  PROPERTIES TIMEOUT 300)  # a hang fails instead of stalling CI

# The JSON output against docs/output-schema.json (python3-jsonschema, Debian).
add_test(NAME output_schema
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_schema.py $<TARGET_FILE:geograsp-cli> ${PROJECT_SOURCE_DIR})

# CLI smoke tests: exit codes and the first line of the messages.
add_test(NAME cli_help COMMAND geograsp-cli --help)
set_tests_properties(cli_help PROPERTIES PASS_REGULAR_EXPRESSION "grasp.*config")
add_test(NAME cli_version COMMAND geograsp-cli --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "geograsp-cli [0-9]+\\.[0-9]+\\.[0-9]+")
add_test(NAME cli_no_subcommand COMMAND geograsp-cli)
set_tests_properties(cli_no_subcommand PROPERTIES WILL_FAIL TRUE)

# batch --report: well formed, self-contained, and rendered by headless Chromium
# (Debian's chromium, installed by scripts/setup.sh test) with a screenshot check.
find_program(GEOGRASP_CHROMIUM NAMES chromium chromium-browser)
if(NOT GEOGRASP_CHROMIUM)
  set(GEOGRASP_CHROMIUM "")
endif()
add_test(NAME report_html
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_report.py $<TARGET_FILE:geograsp-cli> ${PROJECT_SOURCE_DIR}
          ${GEOGRASP_CHROMIUM})

# The installed package (a separate library-only build: about a minute).
# With the Python module on, its two installs are checked in the same build.
set(geograsp_install_python "")
if(GEOGRASP_PYTHON)
  set(geograsp_install_python ${GEOGRASP_PYTHON_EXECUTABLE})
endif()
add_test(NAME install_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:geograsp-cli>
          ${geograsp_install_python})
set_tests_properties(install_package PROPERTIES TIMEOUT 900)
if(GEOGRASP_SANITIZE)
  # CI runs the sanitizer suite within its time: the shared half of the install test runs in the Release suite.
  set_tests_properties(install_package PROPERTIES ENVIRONMENT GEOGRASP_INSTALL_SHARED=0)
endif()
