# IMU error model, ADIS16448 class (rig/sensors/imu.hpp). Facts: shared/spec/devices.md
# (the defaults of RotorS / PX4's Gazebo IMU plugin).
gyro:
  noise_density: {value: 3.39e-4, unit: rad/s/sqrt(Hz), min: 0.0, max: 1.0, description: gyroscope white noise density}
  bias_random_walk: {value: 3.88e-5, unit: rad/s^2/sqrt(Hz), min: 0.0, max: 1.0, description: gyroscope bias random-walk density}
  bias_correlation_time_s: {value: 1000.0, unit: s, min: 1.0, max: 1.0e6, description: gyroscope bias correlation time}
  turn_on_bias_sigma: {value: 8.7e-3, unit: rad/s, min: 0.0, max: 1.0, description: sigma of the gyroscope bias drawn at power-on}
accelerometer:
  noise_density: {value: 4.0e-3, unit: m/s^2/sqrt(Hz), min: 0.0, max: 1.0, description: accelerometer white noise density}
  bias_random_walk: {value: 6.0e-3, unit: m/s^3/sqrt(Hz), min: 0.0, max: 1.0, description: accelerometer bias random-walk density}
  bias_correlation_time_s: {value: 300.0, unit: s, min: 1.0, max: 1.0e6, description: accelerometer bias correlation time}
  turn_on_bias_sigma: {value: 0.196, unit: m/s^2, min: 0.0, max: 5.0, description: sigma of the accelerometer bias drawn at power-on}
