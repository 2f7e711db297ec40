# Simulator tests: the URDF/MJCF consistency and plant checks are fast ("unit"); each scenario is run
# (some shortened) and its targets asserted ("scenario").
compliant_add_test(test_sim_consistency
  SOURCES test_model_consistency.cpp
  DEPS compliant::sim LABELS unit)
compliant_add_test(test_dynamics_mujoco
  SOURCES test_dynamics_mujoco.cpp
  DEPS compliant::sim LABELS unit)
compliant_add_test(test_sim_scenarios
  SOURCES test_scenarios.cpp
  DEPS compliant::sim LABELS scenario)
compliant_add_test(test_plant_pinhole
  SOURCES test_plant_pinhole.cpp
  DEPS compliant::sim LABELS unit)
# Own executable: allocation_counter.cpp replaces the global operator new and malloc to count the loop
# thread's allocations.
compliant_add_test(test_sim_allocations
  SOURCES test_sim_allocations.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  DEPS compliant::sim LABELS unit)
# Own executable for the same reason: the collision scenario's keys, and its loop counted for allocations.
compliant_add_test(test_collision_scenario
  SOURCES test_collision_scenario.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  DEPS compliant::sim LABELS unit)
compliant_add_test(test_collision_estimation
  SOURCES test_collision_estimation.cpp
  DEPS compliant::sim LABELS unit)
compliant_add_test(test_plant_flexible
  SOURCES test_plant_flexible.cpp
  DEPS compliant::sim LABELS unit)
compliant_add_test(test_plant_realistic
  SOURCES test_plant_realistic.cpp
  DEPS compliant::sim LABELS unit)
compliant_add_test(test_plant_divergence
  SOURCES test_plant_divergence.cpp
  DEPS compliant::sim LABELS unit)
compliant_add_test(test_velocity_limits
  SOURCES test_velocity_limits.cpp test_limits_scenario.cpp
  DEPS compliant::sim LABELS unit)
if(TARGET compliant_sim_render)
  compliant_add_test(test_plant_render
    SOURCES test_plant_render.cpp
    DEPS compliant_sim_render LABELS unit)
endif()
compliant_add_test(test_scenario_overrides
  SOURCES test_scenario_overrides.cpp
  DEPS compliant::sim LABELS unit)
compliant_add_test(test_options_doc
  SOURCES test_options_doc.cpp
  DEPS compliant::sim LABELS unit)
compliant_add_test(test_hold_scenario
  SOURCES test_hold_scenario.cpp
  DEPS compliant::sim LABELS scenario)
compliant_add_test(test_safety_scenarios
  SOURCES test_safety_scenarios.cpp
  DEPS compliant::sim LABELS scenario)
compliant_add_test(test_stream_stop_plant
  SOURCES test_stream_stop_plant.cpp
  DEPS compliant::sim LABELS unit)
# The pick-and-insert scenario (issue 20): the gripper's driver, ten repetitions on the ideal and the
# realistic plant; own executable, since its loop is counted for allocations.
compliant_add_test(test_pin_pick_insert
  SOURCES test_pin_pick_insert.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  DEPS compliant::sim LABELS scenario)
# One shipped config on every joint stiffness from 2000 N·m/rad to rigid (issue 20 item 4).
compliant_add_test(test_stiffness_sweep
  SOURCES test_stiffness_sweep.cpp
  DEPS compliant::sim LABELS scenario)
# The paper's controller as published: no override reaches it, a detector only watches (issue 20 item 2).
compliant_add_test(test_baseline_as_published
  SOURCES test_baseline_as_published.cpp
  DEPS compliant::sim LABELS scenario)
