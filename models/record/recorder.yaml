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
# The run in Foxglove's schemas (rig/record/foxglove_view.hpp): paths and camera images.
foxglove:
  path_sample_period_s: {value: 0.5, unit: s, min: 0.02, max: 60, description: one pose of a MAV's path per this much simulated time (the stride doubles when the path is full)}
  path_publish_period_s: {value: 2.0, unit: s, min: 0.02, max: 600, description: a /paths/<mav> message (the whole path so far) per this much simulated time}
  path_max_poses: {value: 240, unit: count, min: 2, max: 100000, description: "poses in a path message at most: beyond, every second one is dropped, so a long run's messages stay about 30 kB"}
  camera_scale: {value: 0.25, unit: '1', min: 0.01, max: 1, description: "recorded camera images' size relative to the camera's (--record-cameras; quarter size: 480x300 for the landing cameras)"}
  jpeg_quality: {value: 80, unit: '1', min: 1, max: 100, description: JPEG quality of the recorded camera images (OpenCV IMWRITE_JPEG_QUALITY)}
