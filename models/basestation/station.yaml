# The base station's own tunables (basestation/app). Each parameter: value,
# unit, min, max, description. Its receiver's line and timeout are in
# models/devices/gnss_receiver.yaml.

averaging:
  window_s: {value: 2.0, unit: s, min: 0.1, max: 600.0, description: "the offset is the mean of (fix - surveyed position) over the fixes of this last stretch of GNSS time (10 NAV-PVT at 5 Hz: white noise 0.3 m / sqrt(10); a longer window lags the atmospheric drift, about 0.23 m per second with the gnss.yaml atmosphere)"}
  min_fixes: {value: 5, unit: count, min: 1, max: 10000, description: fixes needed in the window before the station reports correcting (surveying until then, and again after an outage)}
broadcast:
  period_s: {value: 1.0, unit: s, min: 0.1, max: 60.0, description: "one correction per this much GNSS time, sent on the first fix of each period (1 Hz, as the paper's base station); no fixes, no broadcast"}
  status_log_period_s: {value: 10.0, unit: s, min: 1.0, max: 3600.0, description: wall-clock interval of the counter line on stderr with --verbose}
