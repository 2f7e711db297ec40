# examples/: numbered, one idea each. Built with the project so they never rot.
add_executable(example_01_one_arm 01_one_arm.cpp)
target_link_libraries(example_01_one_arm PRIVATE compliant::setup)
target_compile_definitions(example_01_one_arm PRIVATE COMPLIANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
