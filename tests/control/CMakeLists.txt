compliant_add_test(test_control
  SOURCES test_friction_observer.cpp test_controller.cpp test_gains.cpp test_gain_rules.cpp test_reference_law.cpp
          test_paper_code.cpp
          ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  DEPS compliant::setup ${orocos_kdl_LIBRARIES} LABELS unit)
# Own executable: the observer and detector against the rigid arm plant, with the allocation counter.
compliant_add_test(test_momentum_observer
  SOURCES test_momentum_observer.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  DEPS compliant::control ${orocos_kdl_LIBRARIES} LABELS unit)
# Own executable: collision detection and reaction inside the controller, on the rigid Gen3 plant.
compliant_add_test(test_collision_reaction
  SOURCES test_collision_reaction.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  DEPS compliant::setup ${orocos_kdl_LIBRARIES} LABELS unit)
# Own executable: power and force limits, damping by design and the feed-forward on the rigid Gen3 plant.
compliant_add_test(test_safety_limits
  SOURCES test_safety_limits.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  DEPS compliant::setup ${orocos_kdl_LIBRARIES} LABELS unit)
