# Install rules and the CMake package config, so that another project can
#   find_package(compliant_control REQUIRED)
#   target_link_libraries(app PRIVATE compliant::control)
include(CMakePackageConfigHelpers)
get_property(exported GLOBAL PROPERTY COMPLIANT_EXPORTED_TARGETS)
if(TARGET compliant_sim)
  set(COMPLIANT_EXPORT_SIM TRUE)
else()
  set(COMPLIANT_EXPORT_SIM FALSE)
endif()
install(TARGETS ${exported} EXPORT compliant_controlTargets
        ARCHIVE DESTINATION lib LIBRARY DESTINATION lib RUNTIME DESTINATION bin)
install(EXPORT compliant_controlTargets NAMESPACE compliant:: DESTINATION lib/cmake/compliant_control)
configure_package_config_file(cmake/compliant_controlConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/compliant_controlConfig.cmake INSTALL_DESTINATION lib/cmake/compliant_control)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/compliant_controlConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/compliant_controlConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/compliant_controlConfigVersion.cmake
        DESTINATION lib/cmake/compliant_control)
install(DIRECTORY models config DESTINATION share/compliant_control)
