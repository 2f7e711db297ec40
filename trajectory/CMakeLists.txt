compliant_add_library(trajectory
  SOURCES
    spline.cpp
    trajectory_buffer.cpp
    trajectory_follower.cpp
  DEPS
    Eigen3::Eigen)
