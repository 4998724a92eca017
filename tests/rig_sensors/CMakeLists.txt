hilrig_test(NAME rig_sensors_test
  SOURCES gauss_markov_test.cpp gnss_error_test.cpp barometer_test.cpp imu_test.cpp
          magnetometer_test.cpp lidar_lite_test.cpp contact_switch_test.cpp
          fused_navigation_test.cpp
  DEPENDS rig_sensors
  LABELS unit)

hilrig_benchmark(NAME rig_sensors_bench
  SOURCES sensors_bench.cpp
  DEPENDS rig_sensors)
