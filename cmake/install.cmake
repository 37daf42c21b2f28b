# Install rules: the library (static, or shared with -DBUILD_SHARED_LIBS=ON;
# position independent either way) as geograsp::core and geograsp::io with
# geograsp::geograsp joining them, the public headers (lib/include/geograsp),
# a CMake package (find_package(geograsp)) and a pkg-config file; the CLI
# when it is built.
include(CMakePackageConfigHelpers)

install(TARGETS geograsp geograsp_core geograsp_io EXPORT geograsp-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The public headers; the internal ones live beside their sources (lib/core, ...).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/include/geograsp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(geograsp_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/geograsp)
install(EXPORT geograsp-targets NAMESPACE geograsp:: DESTINATION ${geograsp_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/geograsp-config.cmake.in
                              ${PROJECT_BINARY_DIR}/geograsp-config.cmake INSTALL_DESTINATION ${geograsp_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/geograsp-config-version.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/geograsp-config.cmake ${PROJECT_BINARY_DIR}/geograsp-config-version.cmake
        DESTINATION ${geograsp_cmake_dir})

configure_file(${PROJECT_SOURCE_DIR}/cmake/geograsp.pc.in ${PROJECT_BINARY_DIR}/geograsp.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/geograsp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(TARGET geograsp-cli)
  install(TARGETS geograsp-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
