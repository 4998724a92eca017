# rig_clock: the rig's scheduler of simulated time: clock modes (lockstep,
# realtime, scaled:N), pacing, the per-period output order, the lockstep
# barrier with bounded waits for each autonomy, and output-period jitter.
hilrig_module(NAME rig_clock
  SOURCES
    src/clock_mode.cpp
    src/wall_clock.cpp
    src/sim_clock.cpp
    src/jitter_meter.cpp
    src/lockstep_barrier.cpp
    src/output_schedule.cpp
    src/control_loop.cpp
  DEPENDS Threads::Threads)
