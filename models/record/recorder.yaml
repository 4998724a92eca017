# MCAP recorder of a run (rig/record, docs/recording.md).
# Each parameter: value, unit, min, max, description (linted by tests/params).
recorder:
  chunk_duration_s: {value: 1.0, unit: s, min: 0.001, max: 1.0, description: simulated time after a chunk's first message at which the chunk is written; bounds the data a killed run loses}
  chunk_size_bytes: {value: 4194304, unit: B, min: 1024, max: 1073741824, description: uncompressed chunk size at which a chunk is written early}
  sync_each_chunk: {value: false, unit: bool, description: call fdatasync after every chunk so a power loss also loses at most one chunk (a killed process needs only write)}
# What `rig run` records into RUN/run.mcap (rig/record/run_recording.hpp).
run_recording:
  truth_rate_hz: {value: 50, unit: Hz, min: 1, max: 1000, description: rate of the truth channels (MAVs and landing platform); at most the control rate is useful since truth is sampled once per control period}
  counters_rate_hz: {value: 1, unit: Hz, min: 0.01, max: 100, description: rate of the device traffic and error counter channels}
  downlink_hold_s: {value: 0.1, unit: s, min: 0, max: 1, description: simulated time a downlink message is held before it is written in time order; must exceed the autonomy's reply latency in periods (one period in lockstep) so the file order does not depend on when the socket was read}
