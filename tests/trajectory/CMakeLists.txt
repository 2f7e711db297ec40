compliant_add_test(test_trajectory_spline SOURCES test_spline.cpp DEPS compliant::trajectory LABELS unit)
compliant_add_test(test_trajectory_follower SOURCES test_follower.cpp DEPS compliant::trajectory LABELS unit)
compliant_add_test(test_trajectory_limits SOURCES test_limits.cpp DEPS compliant::trajectory LABELS unit)
# Own executables where the global operator new/delete (and malloc) are replaced to count allocations.
compliant_add_test(test_trajectory_no_alloc
  SOURCES test_no_alloc.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  DEPS compliant::trajectory LABELS unit)
compliant_add_test(test_cartesian_frontend
  SOURCES test_cartesian_frontend.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  DEPS compliant::trajectory LABELS unit)
compliant_add_test(test_trajectory_follower_goals
  SOURCES test_follower_goals.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  DEPS compliant::trajectory LABELS unit)
compliant_add_test(test_trajectory_stream_stop SOURCES test_stream_stop.cpp DEPS compliant::trajectory LABELS unit)
