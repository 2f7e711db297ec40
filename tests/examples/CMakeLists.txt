# The numbered examples (examples/README.md), each run as a user runs it by run_example.sh: exit status 0,
# nothing written, and the lines it prints show what it claims (the patterns). 01 is the law alone (unit);
# 02-04 drive the simulated Frank for a few simulated seconds (scenario).
set(run ${CMAKE_CURRENT_SOURCE_DIR}/run_example.sh)
add_test(NAME example_01_one_arm COMMAND ${run} $<TARGET_FILE:example_01_one_arm>
         "^tau = \\[( -?[0-9]+\\.[0-9]+){7} \\]")
set_tests_properties(example_01_one_arm PROPERTIES LABELS unit)
if(TARGET example_02_streaming)
  # 0.1 s after the last setpoint the watchdog marks the stream stale and stops q* short of that setpoint
  # (the plan would have reached it 0.1 s later); a second later the elbow is at rest.
  add_test(NAME example_02_streaming COMMAND ${run} $<TARGET_FILE:example_02_streaming>
           "^streamed 2\\.5 s of a 0\\.5 Hz"
           "^watchdog: stream stale at t = 2\\.59[0-9] s; .*, [1-9][0-9]*\\.[0-9] mrad short of the last setpoint; follower mode 'hold'"
           "moving -?0\\.00[0-9]+ rad/s$")
  # Blend and gain ramps move the torque by more than 1 N·m in total, by less than 0.1 N·m in any cycle.
  add_test(NAME example_03_blend_and_gains COMMAND ${run} $<TARGET_FILE:example_03_blend_and_gains>
           "^blend joint -> task over 0\\.5 s +torque moved up to +[1-9][0-9]*\\.[0-9]+ [^ ]+ in total, at most 0\\.0"
           "^task stiffness x2 over 0\\.5 s +torque moved up to +[1-9][0-9]*\\.[0-9]+ [^ ]+ in total, at most 0\\.0")
  # One goal succeeds, one is refused at sending (too fast), one aborts on its path tolerance.
  add_test(NAME example_04_trajectory COMMAND ${run} $<TARGET_FILE:example_04_trajectory>
           "^0\\.3 rad out and back in 2 s: succeeded"
           "^the same in 0\\.2 s: refused at sending: .*acceleration"
           "^path tolerance 15 mrad: aborted .*path tolerance \\(position\\) violated")
  set_tests_properties(example_02_streaming example_03_blend_and_gains example_04_trajectory PROPERTIES
                       LABELS scenario)
endif()
