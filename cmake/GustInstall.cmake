# Install and export: another CMake project does
#   find_package(gust COMPONENTS physics)   and links gust::physics
include(CMakePackageConfigHelpers)

set(gust_install_targets gust_core gust_physics gust_scene)
install(TARGETS ${gust_install_targets} EXPORT gustTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Only the public headers, <gust/...>: the kernels, world_impl.h and the loader's toml++ reader
# stay internal, and nothing installed can clash with a game's own engine/ folder.
install(DIRECTORY engine/core/include/gust engine/physics/include/gust engine/scene/include/gust
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT gustTargets NAMESPACE gust:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gust)
configure_package_config_file(cmake/gustConfig.cmake.in
  ${PROJECT_BINARY_DIR}/gustConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gust)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gustConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gustConfig.cmake ${PROJECT_BINARY_DIR}/gustConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gust)

# pkg-config: gust-physics.pc in LIBDIR/pkgconfig, beside LIBDIR/cmake/gust. Its prefix is found
# from the file's own directory (${pcfiledir}), so that no absolute path is baked in.
set(gust_pc_dir ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
file(RELATIVE_PATH gust_pc_up /gust_prefix/${gust_pc_dir} /gust_prefix)
string(REGEX REPLACE "/$" "" gust_pc_up "${gust_pc_up}")
configure_file(cmake/gust-physics.pc.in ${PROJECT_BINARY_DIR}/gust-physics.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/gust-physics.pc DESTINATION ${gust_pc_dir})
