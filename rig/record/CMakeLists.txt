# MCAP recordings and CSV series of a run (docs/recording.md, docs/run-folder.md).
hilrig_module(NAME rig_record
  SOURCES
    src/csv_series_writer.cpp
    src/foxglove_image.cpp
    src/foxglove_view.cpp
    src/json_text.cpp
    src/mcap_format.cpp
    src/mcap_reader.cpp
    src/recorder.cpp
    src/recover.cpp
    src/run_recording.cpp
    src/run_recording_schemas.cpp
    src/run_series.cpp
  DEPENDS firmware_bridge_bytes firmware_bridge_params firmware_bridge_dji firmware_bridge_telemetry
    firmware_bridge_transport rig_devices rig_vehicle rig_world
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json ${OpenCV_LIBS})
# OpenCV encodes the recorded camera images (JPEG).
target_include_directories(rig_record SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
