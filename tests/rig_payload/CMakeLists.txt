hilrig_test(NAME rig_payload_test
  SOURCES lidar_rangefinder_test.cpp gripper_test.cpp
  DEPENDS rig_payload rig_vehicle rig_world rig_sensors
  LABELS unit)
