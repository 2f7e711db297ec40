# sim/: the MuJoCo plant of Frank behind the runtime's HardwareInterface, the scenario runner and its metrics.
find_package(mujoco REQUIRED)
# The scenario runner drives the plant with the runtime's ControlLoop (and trajectory/'s Cartesian front-end).
if(NOT TARGET compliant::runtime)
  message(FATAL_ERROR "sim/ needs the runtime layer (runtime/, trajectory/)")
endif()
compliant_add_library(sim
  SOURCES mujoco_plant.cpp scenario.cpp scenario_targets.cpp scenario_runner.cpp
  DEPS compliant::setup compliant::runtime mujoco::mujoco)
target_compile_definitions(compliant_sim PRIVATE COMPLIANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
