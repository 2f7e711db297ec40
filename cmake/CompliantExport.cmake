# Install rules, the CMake package config and a pkg-config file, so that another project can
#   find_package(compliant_control REQUIRED)
#   target_link_libraries(app PRIVATE compliant::control)
# The install is relocatable: nothing below refers to the source or build tree.
include(CMakePackageConfigHelpers)
get_property(exported GLOBAL PROPERTY COMPLIANT_EXPORTED_TARGETS)
if(TARGET compliant_sim)
  set(COMPLIANT_EXPORT_SIM TRUE)
else()
  set(COMPLIANT_EXPORT_SIM FALSE)
endif()
set(COMPLIANT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/compliant_control)
install(TARGETS ${exported} EXPORT compliant_controlTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT compliant_controlTargets NAMESPACE compliant:: DESTINATION ${COMPLIANT_CMAKE_DIR})
configure_package_config_file(cmake/compliant_controlConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/compliant_controlConfig.cmake INSTALL_DESTINATION ${COMPLIANT_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/compliant_controlConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/compliant_controlConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/compliant_controlConfigVersion.cmake
              cmake/CompliantKdlParser.cmake
        DESTINATION ${COMPLIANT_CMAKE_DIR})

# pkg-config: the model, law, set-up, trajectory and runtime layers (the simulator needs CMake).
file(RELATIVE_PATH COMPLIANT_PC_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
configure_file(cmake/compliant_control.pc.in ${CMAKE_CURRENT_BINARY_DIR}/compliant_control.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/compliant_control.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# Data: robot models, controller configurations, scenarios (compliant_sim finds them relative to its prefix).
install(DIRECTORY models config scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/compliant_control)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/compliant_control)
