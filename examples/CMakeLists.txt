# examples/: numbered, one idea each (README.md). Built with the project so they never rot; tests/CMakeLists.txt
# runs each (tests/examples/run_example.sh).
function(compliant_add_example name)
  add_executable(example_${name} ${name}.cpp)
  target_link_libraries(example_${name} PRIVATE ${ARGN})
  target_compile_options(example_${name} PRIVATE ${COMPLIANT_WARNINGS})
  target_compile_definitions(example_${name} PRIVATE COMPLIANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

compliant_add_example(01_one_arm compliant::setup)
# 02 onwards drive the simulated Frank (simulated_frank.hpp): only with the MuJoCo layer.
if(TARGET compliant::sim)
  foreach(name 02_streaming 03_blend_and_gains 04_trajectory)
    compliant_add_example(${name} compliant::sim)
  endforeach()
endif()
