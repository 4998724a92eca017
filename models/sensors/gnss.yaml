# GNSS error model (rig/sensors/gnss_error.hpp). Facts: shared/spec/devices.md.
# The atmospheric error is common to every receiver in the arena; the paper saw the
# field centre drift by up to 7.9 m over 1280 s (3.76 m over 914 s). With per-axis
# sigma s and correlation time tau, the expected horizontal drift after t is
# sqrt(4 s^2 (1 - exp(-t/tau))): 7.5 m RMS after 1280 s with the values below.
atmosphere:
  sigma_horizontal_m: {value: 4.0, unit: m, min: 0.0, max: 50.0, description: stationary standard deviation of the common error per horizontal axis (assumption fitted to the paper's 7.9 m over 1280 s)}
  sigma_vertical_m: {value: 6.0, unit: m, min: 0.0, max: 50.0, description: stationary standard deviation of the common vertical error (assumption; vertical GNSS error is typically 1.5x horizontal)}
  correlation_time_s: {value: 600.0, unit: s, min: 10.0, max: 100000.0, description: correlation time of the first-order Gauss-Markov atmospheric error (minutes; PX4 uses 60 s)}
receiver:
  noise_horizontal_m: {value: 0.3, unit: m, min: 0.0, max: 10.0, description: per-receiver white position noise per horizontal axis per epoch}
  noise_vertical_m: {value: 0.6, unit: m, min: 0.0, max: 20.0, description: per-receiver white vertical position noise per epoch}
  noise_velocity_m_s: {value: 0.05, unit: m/s, min: 0.0, max: 2.0, description: per-receiver white velocity noise per axis per epoch (u-blox M8 class 0.05 m/s)}
  multipath_sigma_m: {value: 0.2, unit: m, min: 0.0, max: 10.0, description: stationary sigma of the per-receiver multipath error per horizontal axis}
  multipath_time_s: {value: 10.0, unit: s, min: 0.1, max: 1000.0, description: correlation time of the multipath error}
  satellites_nominal: {value: 12, unit: count, min: 4, max: 40, description: satellites used in open sky}
  satellites_min: {value: 7, unit: count, min: 4, max: 40, description: fewest satellites the slow variation goes down to}
  satellite_change_rate_hz: {value: 0.02, unit: 1/s, min: 0.0, max: 1.0, description: rate of +-1 changes of the satellite count}
  hdop_nominal: {value: 0.8, unit: '1', min: 0.3, max: 20.0, description: HDOP with the nominal satellite count}
  vdop_ratio: {value: 1.6, unit: '1', min: 0.5, max: 5.0, description: ratio VDOP / HDOP}
  uere_m: {value: 2.5, unit: m, min: 0.1, max: 20.0, description: user equivalent range error used for the reported accuracy (accuracy = DOP x UERE)}
  outage_rate_hz: {value: 0.0, unit: 1/s, min: 0.0, max: 1.0, description: rate of random outages (0 in open sky; outages come from the fault schedule)}
  outage_mean_duration_s: {value: 5.0, unit: s, min: 0.0, max: 600.0, description: mean duration of a random outage (exponential)}
