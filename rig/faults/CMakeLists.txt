# rig_faults: the fault schedule of a scenario (docs/faults.md): which fault acts
# on which device, when it starts (a time or a condition on the truth), how long
# it lasts and with which parameters; and the injector that switches the fault
# hooks of the transports, sensors, devices, vehicle and world on and off.
hilrig_module(NAME rig_faults
  SOURCES src/fault_kind.cpp src/fault_schedule.cpp src/fault_injector.cpp
  DEPENDS rig_scenario rig_sensors rig_devices rig_payload rig_vehicle rig_world firmware_bridge_params
          firmware_bridge_transport Eigen3::Eigen)
