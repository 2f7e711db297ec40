# setup/: files → validated objects. YAML controller configurations (and the YAML reading helper the
# scenario files share) → RobotModel, ControllerOptions, GainSets. Non-real-time.
compliant_add_library(setup
  SOURCES yaml_reader.cpp controller_setup.cpp
  DEPS compliant::control yaml-cpp)
