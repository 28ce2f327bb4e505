include(CMakePackageConfigHelpers)
set(GCM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gcm)
install(EXPORT gcmTargets NAMESPACE gcm:: DESTINATION ${GCM_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gcmConfig.cmake.in
  ${PROJECT_BINARY_DIR}/gcmConfig.cmake INSTALL_DESTINATION ${GCM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gcmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gcmConfig.cmake ${PROJECT_BINARY_DIR}/gcmConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake
        DESTINATION ${GCM_CMAKE_DIR})
