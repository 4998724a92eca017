# rig_payload: the picking MAV's payload in the ODE world: the LIDAR-Lite v3 as a
# ray cast from its mount into the range error model, the gripper (damped ball
# joint, telescopic rod, rod switch, electromagnet) and the disks it picks.
hilrig_module(NAME rig_payload
  SOURCES
    src/lidar_rangefinder.cpp
    src/gripper.cpp
  DEPENDS rig_world rig_sensors firmware_bridge_params PkgConfig::ODE Eigen3::Eigen)
