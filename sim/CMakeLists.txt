# sim/: the MuJoCo plant of Frank behind the runtime's HardwareInterface, the scenario runs, their metrics
# (metrics/, one file per family) and output files.
find_package(mujoco REQUIRED)
# The scenario runner drives the plant with the runtime's ControlLoop (and trajectory/'s Cartesian front-end).
if(NOT TARGET compliant::runtime)
  message(FATAL_ERROR "sim/ needs the runtime layer (runtime/, trajectory/)")
endif()
compliant_add_library(sim
  SOURCES mujoco_plant.cpp plant_options.cpp plant_model_edits.cpp scenario.cpp scenario_targets.cpp scenario_run.cpp scenario_runner.cpp scenario_controller.cpp
          hole_search.cpp pin_pick_insert_source.cpp
          plant_binding.cpp plant_joint_physics.cpp plant_sensors.cpp plant_divergence.cpp mujoco_messages.cpp
          run_output.cpp metrics/metric_set.cpp metrics/tracking.cpp metrics/pin_insertion.cpp
          metrics/pushes.cpp metrics/blending.cpp metrics/timing.cpp metrics/vibration.cpp metrics/collision.cpp metrics/hold.cpp
          metrics/pin_pick.cpp
  DEPS compliant::setup compliant::runtime mujoco::mujoco)
# The private headers (scenario_run_state.hpp, run_output.hpp, metrics/*.hpp) are found from here only.
target_include_directories(compliant_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
