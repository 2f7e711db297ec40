compliant_add_test(test_runtime
  SOURCES test_lockfree.cpp test_timing.cpp test_loop.cpp test_reference_source.cpp test_initial_state.cpp
          test_collision_commands.cpp
  DEPS compliant::runtime compliant::setup
  LABELS unit)
# Own executable: tests/support's allocation counter replaces the global operator new/delete and malloc.
compliant_add_test(test_runtime_threaded
  SOURCES test_threaded.cpp test_gain_commands.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  DEPS compliant::runtime compliant::setup
  LABELS unit)
