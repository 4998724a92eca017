hilrig_module(NAME rig_sensors
  SOURCES src/gauss_markov.cpp src/gnss_error.cpp src/barometer.cpp src/imu.cpp
          src/magnetometer.cpp src/lidar_lite.cpp src/contact_switch.cpp
          src/fused_navigation.cpp src/navigation_sensors.cpp
  DEPENDS Eigen3::Eigen firmware_bridge_params)
