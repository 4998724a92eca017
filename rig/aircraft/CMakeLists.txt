hilrig_module(NAME rig_aircraft
  SOURCES src/fc_vehicle_adapter.cpp
  DEPENDS rig_devices rig_sensors rig_vehicle rig_world firmware_bridge_field_frame)
