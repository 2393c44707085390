# SPDX-License-Identifier: MIT
# Install rules and the CMake package: find_package(Tilth CONFIG) gives Tilth::core,
# Tilth::plugin_api, Tilth_PLUGIN_DIR and tilth_add_plugin().
include(CMakePackageConfigHelpers)
set(TILTH_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Tilth)

install(TARGETS tilth_core tilth_plugin_api EXPORT TilthTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS tilth RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/include/tilth DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT TilthTargets NAMESPACE Tilth:: DESTINATION ${TILTH_CMAKE_INSTALL_DIR})
# The build tree is a package too (fmt's build-tree export).
export(EXPORT TilthTargets NAMESPACE Tilth:: FILE ${PROJECT_BINARY_DIR}/TilthTargets.cmake)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/TilthConfig.cmake.in ${PROJECT_BINARY_DIR}/TilthConfig.cmake
  INSTALL_DESTINATION ${TILTH_CMAKE_INSTALL_DIR}
  PATH_VARS TILTH_PLUGIN_INSTALL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/TilthConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/TilthConfig.cmake ${PROJECT_BINARY_DIR}/TilthConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/TilthPlugin.cmake DESTINATION ${TILTH_CMAKE_INSTALL_DIR})
