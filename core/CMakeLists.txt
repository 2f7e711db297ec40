# core/: the vocabulary every layer shares (joint state and target, spatial types, angles, pose error, the
# exception root, the version). Header-only: include/compliant/core/.
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/include/compliant/core/version.hpp @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/compliant/core/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/compliant/core)
compliant_add_library(core DEPS Eigen3::Eigen)
