# Installs the framework, its headers, the host and the plugins, and exports a CMake package so
# out-of-tree plugins can do `find_package(pdeode)` and `pdeode_add_plugin(...)`.
include(CMakePackageConfigHelpers)

install(TARGETS pdeode_framework EXPORT pdeodeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# version.h.in is the build's template; the configured version.h is installed below instead.
install(DIRECTORY framework/include/pdeode DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN "*.in" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/framework/include/pdeode/core/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pdeode/core)
install(EXPORT pdeodeTargets NAMESPACE pdeode:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pdeode)

configure_package_config_file(cmake/pdeodeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pdeodeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pdeode)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pdeodeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pdeodeConfig.cmake
              ${PROJECT_BINARY_DIR}/pdeodeConfigVersion.cmake
              cmake/PdeodePlugin.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pdeode)

# The same package from the build tree, so tests can build an out-of-tree plugin without
# installing anything. PdeodePlugin.cmake is copied beside the config, as in an install, so one
# pdeodeConfig.cmake serves both and names no source-tree path.
export(EXPORT pdeodeTargets NAMESPACE pdeode:: FILE ${PROJECT_BINARY_DIR}/pdeodeTargets.cmake)
configure_file(cmake/PdeodePlugin.cmake ${PROJECT_BINARY_DIR}/PdeodePlugin.cmake COPYONLY)
