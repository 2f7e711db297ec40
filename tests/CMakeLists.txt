# One folder per layer. Unit tests carry the label "unit" (the sanitizer build runs them); simulator
# scenarios carry "scenario"; wall-clock figures carry "timing" (make test-full only: a busy machine must not
# fail make test). Tests run in the build tree (MuJoCo and the apps write into their working directory).
# The formatting check is not a test: `make lint`, one clang-format call over the tracked files.
foreach(layer model control setup trajectory runtime)
  add_subdirectory(${layer})
endforeach()
if(TARGET compliant_sim)  # the simulator layer is optional (COMPLIANT_BUILD_SIM, MuJoCo found)
  add_subdirectory(sim)
endif()

add_test(NAME replay_end_to_end COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/replay_test.sh
         $<TARGET_FILE:compliant_replay> ${PROJECT_SOURCE_DIR})
set_tests_properties(replay_end_to_end PROPERTIES LABELS unit)
# compliant_sim with a hostile scenario name and --out path: nothing executed, the run works.
if(TARGET compliant_sim_app)
  add_test(NAME sim_hostile_names COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/sim_hostile_names_test.sh
           $<TARGET_FILE:compliant_sim_app> ${PROJECT_SOURCE_DIR})
  set_tests_properties(sim_hostile_names PROPERTIES LABELS unit)
endif()

# find_package(compliant_control) from an installed tree (not under sanitizers: a plain consumer build).
if(NOT COMPLIANT_SANITIZE)
  add_test(NAME package_consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer/run.sh
           ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(package_consumer PROPERTIES LABELS package)
endif()
add_subdirectory(tools)
add_subdirectory(examples)  # the numbered examples run as a user runs them
add_subdirectory(python)  # label "python": the compliant_control package (when python/ was built)
