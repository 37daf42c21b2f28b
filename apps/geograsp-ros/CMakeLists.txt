# The ROS 1 node. geograsp_ros_core (grasp_worker.cpp) needs no ROS: the tests
# build it always; geograsp_node wraps it in roscpp, with -DGEOGRASP_ROS=ON,
# from Debian 12's packages (libroscpp-dev, libsensor-msgs-dev, libstd-msgs-dev,
# libgeometry-msgs-dev, libvisualization-msgs-dev, libtf2-ros-dev).
find_package(Threads REQUIRED)
add_library(geograsp_ros_core STATIC grasp_worker.cpp)
target_include_directories(geograsp_ros_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(geograsp_ros_core PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(geograsp_ros_core PUBLIC geograsp Threads::Threads)

if(GEOGRASP_ROS)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GEOGRASP_ROS_DEPS REQUIRED IMPORTED_TARGET
                    roscpp sensor_msgs std_msgs geometry_msgs visualization_msgs tf2_ros)
  add_executable(geograsp_node node.cpp)
  target_compile_options(geograsp_node PRIVATE -Wall -Wextra)
  target_compile_definitions(geograsp_node PRIVATE ROS_PACKAGE_NAME="geograsp")  # its logger: ros.geograsp
  target_link_libraries(geograsp_node PRIVATE geograsp_ros_core PkgConfig::GEOGRASP_ROS_DEPS)
  install(TARGETS geograsp_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # A package folder that roslaunch finds through ROS_PACKAGE_PATH, without catkin:
  # package.xml, launch/ and a link to the node (build/ros/geograsp; installed, share/geograsp/ros/geograsp).
  set(pkg ${CMAKE_BINARY_DIR}/ros/geograsp)
  add_custom_command(TARGET geograsp_node POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E make_directory ${pkg}/launch
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.xml ${pkg}/package.xml
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/launch/geograsp.launch ${pkg}/launch/geograsp.launch
    COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:geograsp_node> ${pkg}/geograsp_node)
  set(share ${CMAKE_INSTALL_DATADIR}/geograsp/ros/geograsp)
  install(FILES package.xml DESTINATION ${share})
  install(FILES launch/geograsp.launch DESTINATION ${share}/launch)
  file(RELATIVE_PATH to_bin /${share} /${CMAKE_INSTALL_BINDIR})
  install(CODE "file(CREATE_LINK ${to_bin}/geograsp_node \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${share}/geograsp_node SYMBOLIC)")
endif()
