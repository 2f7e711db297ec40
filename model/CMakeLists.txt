# model/: robot description (URDF via urdfdom + KDL) and the allocation-free kinematics/gravity and dynamics passes.
compliant_add_library(model
  SOURCES robot_model.cpp kinematics.cpp dynamics.cpp
  DEPS compliant::core ${orocos_kdl_LIBRARIES}
  PRIVATE_DEPS compliant_kdl_parser urdfdom::urdfdom_model)
target_include_directories(compliant_model SYSTEM PUBLIC ${orocos_kdl_INCLUDE_DIRS})
