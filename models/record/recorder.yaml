# MCAP recorder of a run (rig/record, docs/recording.md).
# Each parameter: value, unit, min, max, description (linted by tests/params).
recorder:
  chunk_duration_s: {value: 1.0, unit: s, min: 0.001, max: 1.0, description: simulated time after a chunk's first message at which the chunk is written; bounds the data a killed run loses}
  chunk_size_bytes: {value: 4194304, unit: B, min: 1024, max: 1073741824, description: uncompressed chunk size at which a chunk is written early}
  sync_each_chunk: {value: false, unit: bool, description: call fdatasync after every chunk so a power loss also loses at most one chunk (a killed process needs only write)}
