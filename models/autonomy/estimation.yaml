# Target and height estimation (paper Sec. 5.1, 5.3). Read by autonomy_estimation
# (load_estimation_params). Each parameter: value, unit, min, max, description.

target_filter:
  accel_psd_m2_s3: {value: 0.5, unit: m^2/s^3, min: 0.000001, max: 10000, description: "white-acceleration spectral density of the constant-velocity model (tuned on the 20 m circle at 15 km/h, 0.87 m/s^2)"}
  measurement_sigma_base_m: {value: 0.05, unit: m, min: 0.0001, max: 100, description: detection position sigma at zero distance}
  measurement_sigma_per_m: {value: 0.01, unit: m/m, min: 0.0, max: 10, description: growth of the detection sigma with horizontal distance}
  initial_velocity_sigma_m_s: {value: 6.0, unit: m/s, min: 0.001, max: 100, description: velocity sigma when the filter starts (vehicle up to 4.17 m/s)}
  gate_chi2: {value: 13.8, unit: "1", min: 0.1, max: 1000000, description: Mahalanobis gate on the 2D innovation (chi-square 2 dof 99.9 %)}
  reinit_after_rejections: {value: 8, unit: "1", min: 1, max: 100000, description: consecutive gated-out detections after which the filter restarts on the newest}
  timeout_s: {value: 2.0, unit: s, min: 0.001, max: 10000, description: without an accepted detection for this long the estimate is invalid and the next detection restarts it}
  motion_model: {value: constant_velocity, unit: "-", description: "constant_velocity (the paper's filter: it landed on the outer part of the platform in the curves) or constant_turn (the velocity turns at an estimated rate; predicts 1 s through a curve at a quarter of the error, but landed worse in closed loop, where the MPC's interception assumes a constant velocity: docs/field-record.md)"}
  turn_rate_time_constant_s: {value: 1.0, unit: s, min: 0.01, max: 100, description: smoothing of the turn-rate estimate (the figure eight changes its turn direction every half lap)}
  turn_rate_baseline_s: {value: 0.5, unit: s, min: 0.02, max: 10, description: "the heading change is measured over this long: the filtered velocity's heading carries a few hundredths of a radian of noise"}
  turn_rate_max_rad_s: {value: 0.6, unit: rad/s, min: 0.0, max: 10, description: bound of the turn-rate estimate (the track's 20 m curves at 4.17 m/s turn at 0.21 rad/s)}
  turn_min_speed_m_s: {value: 1.0, unit: m/s, min: 0.0, max: 100, description: below this estimated speed the heading is noise and the model turns nothing}
  max_measurement_age_s: {value: 0.3, unit: s, min: 0.0, max: 100, description: detections older than the filter time by more than this are dropped}

visual_height:
  window: {value: 9, unit: "1", min: 1, max: 1000, description: raw height offsets kept for the median}
  min_samples: {value: 3, unit: "1", min: 1, max: 1000, description: raw offsets needed before the first correction}
  time_constant_s: {value: 1.0, unit: s, min: 0.001, max: 10000, description: smoothing time constant of the offset}
  max_rate_m_s: {value: 0.5, unit: m/s, min: 0.0001, max: 100, description: largest rate of change of the offset (barometer drift is slow)}
  gate_m: {value: 0.3, unit: m, min: 0.001, max: 100, description: an offset farther than this from the window median is an outlier}
  min_height_above_pattern_m: {value: 1.0, unit: m, min: 0.0, max: 100, description: closer to the pattern the ring is not trusted for the height (paper's spurious detection 10 cm above it)}
  min_confidence: {value: 0.85, unit: "1", min: 0.0, max: 1.0, description: least detection confidence for a height measurement}

# Laser height correction (paper Sec. 5.3; autonomy/estimation/laser_height.hpp):
# the LIDAR-Lite's range corrects the barometer's drift, with the sunlight fault's
# low false returns (Sec. 7) kept out. docs/treasure-hunt-mission.md says how.
laser_height:
  min_range_m: {value: 0.1, unit: m, min: 0, max: 100, description: shorter attitude-corrected ranges are not used (paper)}
  max_range_m: {value: 6.0, unit: m, min: 0, max: 100, description: longer ones are not used (paper; sunlight above)}
  mount_depth_m: {value: 0.07, unit: m, min: -2, max: 2, description: "LIDAR below the body origin along body down (the picking payload's mount; its 0.15 m forward offset is neglected: under 3 cm at 10 deg of pitch)"}
  gate_m: {value: 0.5, unit: m, min: 0.01, max: 100, description: "largest offset innovation accepted (the drop box's 0.3 m rim passes)"}
  drift_rate_m_s: {value: 0.02, unit: m/s, min: 0, max: 10, description: the gate grows this fast without accepted ranges (barometer drift is slower)}
  time_constant_s: {value: 0.5, unit: s, min: 0.001, max: 1000, description: the offset follows accepted ranges with this time constant}
  relock_samples: {value: 10, unit: "1", min: 2, max: 10000, description: consecutive agreeing ranges needed for a new offset}
  relock_spread_m: {value: 0.15, unit: m, min: 0.001, max: 10, description: their offsets lie within this of their median}
  relock_max_height_m: {value: 4.0, unit: m, min: 0, max: 100, description: "a new offset is taken only this low, where the sunlight fault does not act (above 6 m)"}
  relock_max_jump_m: {value: 1.0, unit: m, min: 0.01, max: 100, description: "a new offset differs from a valid one by at most this (the arena's ground: boxes 0.3 m, bases 0.2 m; a payload in the beam would be metres)"}
  payload_reach_m: {value: 0.6, unit: m, min: 0, max: 5, description: "while a disk hangs from the gripper, ranges shorter than this may be the disk swinging into the beam (magnet 0.39 m below the body, disk 0.2 m across): not used"}
  relock_motion_tolerance_m: {value: 0.2, unit: m, min: 0.001, max: 10, description: "over the relock samples the laser height moves like the barometer and the commanded climb, within this"}
