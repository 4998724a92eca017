# Garmin LIDAR-Lite v3 range error model (rig/sensors/lidar_lite.hpp). Facts: shared/spec/devices.md.
max_range_m: {value: 40.0, unit: m, min: 1.0, max: 100.0, description: range with a return from a 70 % reflective target}
near_sigma_m: {value: 0.025, unit: m, min: 0.0, max: 1.0, description: 1-sigma error below far_threshold_m (datasheet +-2.5 cm typical)}
far_sigma_m: {value: 0.10, unit: m, min: 0.0, max: 1.0, description: 1-sigma error at far_threshold_m and beyond (datasheet +-10 cm typical)}
far_threshold_m: {value: 5.0, unit: m, min: 0.0, max: 40.0, description: range where the accuracy changes}
mean_offset_fraction: {value: 0.01, unit: '1', min: 0.0, max: 0.1, description: per-unit mean error drawn uniformly in +-this fraction of range (datasheet +-1 % mean)}
ripple_fraction: {value: 0.01, unit: '1', min: 0.0, max: 0.1, description: ripple amplitude as a fraction of range (datasheet +-1 % ripple)}
ripple_period_m: {value: 1.7, unit: m, min: 0.01, max: 100.0, description: period of the ripple over range (assumption; not in the datasheet)}
nonlinear_range_m: {value: 1.0, unit: m, min: 0.0, max: 5.0, description: below this range the error is nonlinear (datasheet)}
nonlinear_max_m: {value: 0.05, unit: m, min: -0.5, max: 0.5, description: extra error at zero range, fading quadratically to zero at nonlinear_range_m (assumption)}
no_return_distance_cm: {value: 1, unit: cm, min: 0, max: 65535, description: distance register reported with no return (1 cm on later units)}
sunlight_height_threshold_m: {value: 6.0, unit: m, min: 0.0, max: 40.0, description: height above which bright sunlight causes false returns (the paper's failure)}
sunlight_false_rate_hz: {value: 5.0, unit: 1/s, min: 0.0, max: 1000.0, description: rate of false returns while in sunlight above the threshold (assumption)}
sunlight_false_min_m: {value: 0.3, unit: m, min: 0.0, max: 40.0, description: shortest false range}
sunlight_false_max_m: {value: 3.0, unit: m, min: 0.0, max: 40.0, description: longest false range (low but valid-looking)}
