hilrig_test(NAME rig_clock_test
  SOURCES clock_mode_test.cpp sim_clock_test.cpp jitter_meter_test.cpp lockstep_barrier_test.cpp
          output_schedule_test.cpp control_loop_test.cpp
  DEPENDS rig_clock
  LABELS unit)
