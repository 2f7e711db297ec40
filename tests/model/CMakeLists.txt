compliant_add_test(test_model SOURCES test_robot_model.cpp test_kinematics.cpp test_robot_files.cpp
                   DEPS compliant::model LABELS unit)
