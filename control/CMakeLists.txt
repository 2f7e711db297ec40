# control/: the compliant law (pure maths over model/; no ROS, no MuJoCo, no I/O in the cycle).
compliant_add_library(control
  SOURCES gain_schedule.cpp sliding_window_integral.cpp friction_observer.cpp pose_error.cpp
          torque_limiter.cpp compliant_controller.cpp config_loader.cpp
  DEPS compliant::model
  PRIVATE_DEPS yaml-cpp)
