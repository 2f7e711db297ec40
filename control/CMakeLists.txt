# control/: the compliant law (pure maths over model/; no files, no ROS, no MuJoCo, no I/O in the cycle).
compliant_add_library(control
  SOURCES gains.cpp gain_schedule.cpp sliding_window_integral.cpp friction_observer.cpp torque_limiter.cpp
          controller_options.cpp option_tables.cpp compliant_controller.cpp controller_cycle.cpp
          controller_law.cpp controller_guards.cpp
          momentum_observer.cpp collision_detector.cpp collision_monitor.cpp
          power_force_limits.cpp damping_design.cpp stiffness_adaptation.cpp
  DEPS compliant::model)
