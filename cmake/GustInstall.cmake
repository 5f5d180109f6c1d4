# Install and export: another CMake project does
#   find_package(gust COMPONENTS physics)   and links gust::physics
include(CMakePackageConfigHelpers)

set(gust_install_targets gust_core gust_physics gust_scene)
install(TARGETS ${gust_install_targets} EXPORT gustTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY engine/core engine/physics engine/scene
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gust/engine
  FILES_MATCHING PATTERN "*.h"
  PATTERN "toml_reader.h" EXCLUDE)  # internal to gust::scene: it includes toml++
install(EXPORT gustTargets NAMESPACE gust:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gust)
configure_package_config_file(cmake/gustConfig.cmake.in
  ${PROJECT_BINARY_DIR}/gustConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gust)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gustConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gustConfig.cmake ${PROJECT_BINARY_DIR}/gustConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gust)
