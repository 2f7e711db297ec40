# allocation_counter.cpp replaces the global operator new and malloc (test_dynamics counts compute()'s).
compliant_add_test(test_model SOURCES test_robot_model.cpp test_kinematics.cpp test_robot_files.cpp test_dynamics.cpp
                   ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
                   DEPS compliant::model LABELS unit)
