# sim/: the MuJoCo plant of Frank behind the runtime's HardwareInterface, the scenario runner and its metrics.
find_package(mujoco REQUIRED)
set(_sim_deps compliant::control mujoco::mujoco yaml-cpp)
if(TARGET compliant::runtime)
  list(APPEND _sim_deps compliant::runtime)
endif()
compliant_add_library(sim
  SOURCES mujoco_plant.cpp dls_ik.cpp scenario.cpp scenario_runner.cpp
  DEPS ${_sim_deps})
target_compile_definitions(compliant_sim PRIVATE COMPLIANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
