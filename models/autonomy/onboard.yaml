# The onboard program's own tunables (autonomy/app). Each parameter: value,
# unit, min, max, description.

target_tracker:
  body_origin_above_ground_on_feet_m: {value: 0.27, unit: m, min: 0.0, max: 2.0, description: "height of the body origin (where the flight controller's height refers to) above the ground when the MAV stands on its feet; the barometric height reads 0 there (M100 with its landing gear, measured from the feet's pads)"}
  visible_timeout_s: {value: 0.2, unit: s, min: 0.001, max: 10.0, description: the pattern counts as visible while its last accepted detection is at most this old (8 frames at 40 Hz)}
  nearest_sample_s: {value: 0.02, unit: s, min: 0.0, max: 1.0, description: "a frame stamped up to this far before or after the broadcast history uses the nearest broadcast (two broadcast periods); farther, the frame is refused as without state"}
  history_s: {value: 1.0, unit: s, min: 0.05, max: 10.0, description: broadcast history kept to find the attitude and height at each frame's exposure}

gnss_correction:
  stale_timeout_s: {value: 3.0, unit: s, min: 0.1, max: 600.0, description: "the base station's correction is applied while its last correcting message is at most this old in flight-controller time (three 1 Hz broadcasts: two may be lost); then the raw GNSS position is used until the next one"}
  max_field_mismatch_m: {value: 1.0, unit: m, min: 0.0, max: 1000.0, description: messages whose field centre lies farther than this from the configured one are refused (another field or a misconfigured station)}
  max_bearing_mismatch_deg: {value: 1.0, unit: deg, min: 0.0, max: 180.0, description: messages whose field x bearing differs from the configured one by more than this are refused}
  blend_s: {value: 1.0, unit: s, min: 0.0, max: 10.0, description: "a new offset is blended in linearly over this long from the one in effect instead of applied as a step (the offsets arrive at 1 Hz and the atmosphere behind them moves about 0.2 m per second: a step each second moved a visual servo's stale target off the disk); 0: steps"}
  adopt_grid_s: {value: 0.25, unit: s, min: 0.02, max: 10.0, description: "a received correction is adopted at the first control step of each cell of this length in flight-controller time, so a datagram delivered up to a cell late (loopback UDP trailing the pty under load) changes nothing and lockstep runs repeat exactly; the 1 Hz offset changes slowly"}

# Periodic work, in flight-controller time from the first control step (the same rates
# whatever the control period; each a whole number of control periods).
schedule:
  downlink_period_s: {value: 0.2, unit: s, min: 0.005, max: 60.0, description: "one downlink message per window of this length (5 Hz), sent on the window's last control step so it carries the whole window; a step with mission events sends one at once"}
  status_log_period_s: {value: 1.0, unit: s, min: 0.005, max: 600.0, description: "with --verbose, the mission state, flight status and position are logged on the first control step of each window of this length"}
  summary_log_period_s: {value: 5.0, unit: s, min: 0.005, max: 3600.0, description: "the payload node's counters (and with --verbose the perception's) are logged on the first control step of each window of this length"}
