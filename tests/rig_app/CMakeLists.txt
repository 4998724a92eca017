hilrig_test(NAME rig_run_test
  SOURCES rig_run_test.cpp
  DEPENDS rig_supervisor nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 600)
# The programs under test must exist before the test runs.
add_dependencies(rig_run_test rig autonomy basestation)

# The recording of a real run: counts, schemas (@mcap/core, as tests/rig_record
# installs it), byte-identical lockstep runs, a run killed with SIGKILL.
hilrig_test(NAME rig_recording_test
  SOURCES rig_recording_test.cpp
  DEPENDS rig_record rig_supervisor nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 400)
target_include_directories(rig_recording_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../rig_record)
add_dependencies(rig_recording_test rig autonomy)

# `rig serve` with a picking MAV, from outside over CAN-over-UDP: payload-node
# status at 100 Hz, LIDAR against the geometry, magnet command, LIDAR and rod faults.
hilrig_test(NAME rig_payload_bench_test
  SOURCES rig_payload_bench_test.cpp
  DEPENDS rig_supervisor firmware_bridge_params firmware_bridge_payload firmware_bridge_transport
          nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 120)
add_dependencies(rig_payload_bench_test rig)

# The paper's field record as scenarios, and every fault of c1_landing_faults ending
# on the platform (docs/field-record.md): full lockstep landings, so label slow.
hilrig_test(NAME rig_field_record_test
  SOURCES field_record_test.cpp
  DEPENDS rig_supervisor nlohmann_json::nlohmann_json
  LABELS slow
  TIMEOUT 1500)
add_dependencies(rig_field_record_test rig autonomy basestation)

# The treasure hunt's four faults (models/scenarios/c3_fault_*.yaml), each flown by the
# unmodified autonomy for three to four simulated minutes.
hilrig_test(NAME rig_treasure_hunt_faults_test
  SOURCES treasure_hunt_faults_test.cpp
  DEPENDS rig_supervisor nlohmann_json::nlohmann_json
  LABELS slow
  TIMEOUT 2400)
add_dependencies(rig_treasure_hunt_faults_test rig autonomy basestation)

# `rig check` on the corpus of malformed scenario and model files (tests/rig_app/malformed):
# exit code 2, file, line and key in the message, no crash, no hang.
hilrig_test(NAME rig_malformed_files_test
  SOURCES malformed_files_test.cpp
  DEPENDS rig_supervisor
  LABELS integration
  TIMEOUT 300)
add_dependencies(rig_malformed_files_test rig)

# `rig serve`'s listening sockets, from /proc/net: all on loopback.
hilrig_test(NAME rig_exposure_test
  SOURCES rig_exposure_test.cpp
  DEPENDS rig_supervisor
  LABELS integration
  TIMEOUT 60)
add_dependencies(rig_exposure_test rig)

# Crash and restart with real processes: a folder holding a run refused without
# --force; `rig serve` killed with SIGKILL (hang-ups seen, devices gone) and
# restarted on the same folder (the same device map, the bench reconnects).
hilrig_test(NAME rig_restart_test
  SOURCES rig_restart_test.cpp
  DEPENDS rig_supervisor firmware_bridge_camera firmware_bridge_payload firmware_bridge_transport
          nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 180)
add_dependencies(rig_restart_test rig autonomy)

# `rig run` of the treasure hunt (c3_treasure_hunt_1mav, a 6 s trial) without the
# autonomy: lockstep to the time limit, result.json with the treasure-hunt judge's score,
# the series, the top view and the payload channel of run.mcap.
hilrig_test(NAME rig_treasure_hunt_run_test
  SOURCES treasure_hunt_run_test.cpp
  DEPENDS rig_record rig_supervisor nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 900)
target_include_directories(rig_treasure_hunt_run_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../rig_record)
add_dependencies(rig_treasure_hunt_run_test rig basestation autonomy)
