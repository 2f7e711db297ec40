compliant_add_test(test_setup SOURCES test_controller_setup.cpp DEPS compliant::setup LABELS unit)
