# The Python module (issue 18): geograsp._geograsp (pybind11) plus the package
# geograsp/ (pure Python), assembled in ${PROJECT_BINARY_DIR}/python so that
# PYTHONPATH=build/python python3 -c "import geograsp" works from the build.
# Offline, from Debian's packages: pybind11-dev, python3-dev, python3-numpy.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's interpreter: the one Debian's numpy, pytest and Open3D belong to
  # (another python3 first in PATH, a pyenv one, would not see them).
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)
set(GEOGRASP_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for")

set(geograsp_py_dir ${PROJECT_BINARY_DIR}/python/geograsp)
pybind11_add_module(_geograsp src/module.cpp)
target_link_libraries(_geograsp PRIVATE geograsp geograsp_lccp_loader)
target_include_directories(_geograsp PRIVATE ${PROJECT_SOURCE_DIR}/lib)
# cluster.method=lccp (scripts/segmentation_eval.py's comparison): the plugin, loaded only when asked
# for, from the package's folder (installed) or build/lib (lib/lccp/plugin.hpp).
if(TARGET geograsp_lccp_plugin)
  add_dependencies(_geograsp geograsp_lccp_plugin)
endif()
target_compile_options(_geograsp PRIVATE -Wall -Wextra)
set_target_properties(_geograsp PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${geograsp_py_dir})

set(geograsp_py_files geograsp/__init__.py geograsp/__init__.pyi geograsp/py.typed)
# The pure-Python files, copied beside the module whenever they change.
set(geograsp_py_copies "")
foreach(f ${geograsp_py_files})
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${PROJECT_BINARY_DIR}/python/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND geograsp_py_copies ${PROJECT_BINARY_DIR}/python/${f})
endforeach()
add_custom_target(geograsp_python_files ALL DEPENDS ${geograsp_py_copies})
add_dependencies(_geograsp geograsp_python_files)

# cmake --install puts the package where Debian's python3 looks for the prefix
# (/usr/local/lib/python3.11/dist-packages for /usr/local); another prefix
# needs PYTHONPATH, or -DGEOGRASP_PYTHON_INSTALL_DIR=...
set(GEOGRASP_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the geograsp package (relative to the prefix, or absolute)")
install(TARGETS _geograsp LIBRARY DESTINATION ${GEOGRASP_PYTHON_INSTALL_DIR}/geograsp)
if(TARGET geograsp_lccp_plugin)
  install(TARGETS geograsp_lccp_plugin LIBRARY DESTINATION ${GEOGRASP_PYTHON_INSTALL_DIR}/geograsp)
endif()
foreach(f ${geograsp_py_files})
  install(FILES ${f} DESTINATION ${GEOGRASP_PYTHON_INSTALL_DIR}/geograsp)
endforeach()

if(GEOGRASP_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set(geograsp_py_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "GEOGRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "GEOGRASP_CLI=$<TARGET_FILE:geograsp-cli>")
  if(GEOGRASP_SANITIZE)
    # An instrumented module in an uninstrumented interpreter: ASan's runtime
    # must be loaded first; the interpreter's own allocations are not ours to
    # report (leaks), and a small quarantine keeps the memory test meaningful.
    # libstdc++ too: python3 does not link it, and ASan must find the real
    # __cxa_throw when it starts, or the first C++ exception aborts.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE stdcxx
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND geograsp_py_env "LD_PRELOAD=${asan} ${stdcxx}"
         "ASAN_OPTIONS=abort_on_error=1:detect_leaks=0:quarantine_size_mb=16:allocator_may_return_null=1"
         "GEOGRASP_SANITIZED=1")
  endif()
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${geograsp_py_env}" TIMEOUT 600)
  if(GEOGRASP_ROS)
    # The node under a roscore of its own (127.0.0.1, a free port), and bags written
    # with rosbag: Debian's rospy and rosbag drive them, geograsp.read_cloud reads the clouds.
    add_test(NAME ros_node COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/ros/test_node.py
                                   $<TARGET_FILE:geograsp_node> $<TARGET_FILE:geograsp-cli> ${PROJECT_SOURCE_DIR})
    add_test(NAME ros_bag COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/ros/test_bag.py
                                  $<TARGET_FILE:geograsp-cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(ros_node ros_bag PROPERTIES ENVIRONMENT "${geograsp_py_env}" TIMEOUT 600)
  endif()
endif()

