compliant_add_library(trajectory
  SOURCES
    spline.cpp
    trajectory_buffer.cpp
    trajectory_follower.cpp
    follower_goals.cpp
    trajectory_validation.cpp
    tolerances.cpp
    cartesian_frontend.cpp
  DEPS
    compliant::core compliant::model)
