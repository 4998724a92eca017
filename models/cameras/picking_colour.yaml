# Picking MAV colour camera (BFLY-U3-23S6C class, delivered debayered as RGB),
# 1920x1200, 69x85 deg lens looking straight down.
# Body frame: x forward, y left, z up. Optical frame: OpenCV (x right, y down, z view).
camera:
  name: picking_colour
  camera_id: {value: 2, unit: "1", min: 0, max: 65535, description: camera id in frame headers}
  pixel_format: rgb8
  rate_hz: {value: 40, unit: Hz, min: 0.1, max: 1000, description: frame rate}
  # 69x85 deg lens (a 4:3 lens: tan(34.5)/tan(42.5) = 0.75) on the 16:10 sensor
  # with square 5.86 um pixels: 85 deg horizontal with distortion included, so
  # the vertical field is cropped to about 58 deg. Mild barrel distortion.
  lens:
    model: radtan
    width_px: {value: 1920, unit: px, min: 16, max: 16384, description: image width}
    height_px: {value: 1200, unit: px, min: 16, max: 16384, description: image height}
    fx_px: {value: 1114.7, unit: px, min: 1, max: 100000, description: focal length in x (85 deg horizontal field including distortion)}
    fy_px: {value: 1114.7, unit: px, min: 1, max: 100000, description: focal length in y (square pixels)}
    cx_px: {value: 959.5, unit: px, min: 0, max: 16384, description: principal point x (pixel centres at integers)}
    cy_px: {value: 599.5, unit: px, min: 0, max: 16384, description: principal point y}
    k1: {value: -0.08, unit: "1", min: -1.0, max: 1.0, description: radial distortion (OpenCV k1)}
    k2: {value: 0.01, unit: "1", min: -1.0, max: 1.0, description: radial distortion (OpenCV k2)}
    p1: {value: 0.0005, unit: "1", min: -0.1, max: 0.1, description: tangential distortion (OpenCV p1)}
    p2: {value: -0.0003, unit: "1", min: -0.1, max: 0.1, description: tangential distortion (OpenCV p2)}
    k3: {value: 0.0, unit: "1", min: -1.0, max: 1.0, description: radial distortion (OpenCV k3)}
    max_half_angle_deg: {value: 60.0, unit: deg, min: 1.0, max: 89.0, description: rays further off axis are cut by the lens barrel (beyond the sensor corners at 48 deg)}
  mount:
    p_body_m: {value: [0.1, 0.0, -0.1], unit: m, description: optical centre in the body frame}
    yaw_deg: {value: 0.0, unit: deg, min: -180, max: 180, description: viewing direction yaw in the body frame}
    pitch_down_deg: {value: 90.0, unit: deg, min: -90, max: 90, description: viewing direction below the body x-y plane (90 looks straight down)}
    roll_deg: {value: 0.0, unit: deg, min: -180, max: 180, description: roll about the viewing direction}
  sensor:
    exposure_nominal_s: {value: 0.005, unit: s, min: 0.00001, max: 0.1, description: exposure at which the renderer's radiance scale is calibrated (a mid-grey scene at 128 DN)}
    exposure_min_s: {value: 0.0005, unit: s, min: 0.00001, max: 0.1, description: auto-exposure lower limit}
    exposure_max_s: {value: 0.012, unit: s, min: 0.00001, max: 0.1, description: auto-exposure upper limit}
    exposure_walk_per_sqrt_s: {value: 0.05, unit: 1/sqrt(s), min: 0.0, max: 10.0, description: random walk of log exposure (auto exposure hunting after brightness changes)}
    gain: {value: 1.0, unit: "1", min: 0.01, max: 100.0, description: analog gain}
    white_balance_walk_per_sqrt_s: {value: 0.02, unit: 1/sqrt(s), min: 0.0, max: 10.0, description: random walk of the log red and blue channel gains relative to green (auto white balance drifting)}
    white_balance_max_log: {value: 0.15, unit: "1", min: 0.0, max: 2.0, description: bound on the magnitude of each log channel gain}
    read_noise_dn: {value: 1.5, unit: DN, min: 0.0, max: 100.0, description: read noise standard deviation}
    shot_noise_dn_per_dn: {value: 0.08, unit: DN, min: 0.0, max: 100.0, description: shot noise variance per DN of signal (inverse of electrons per DN)}
    vignetting_k1: {value: -0.2, unit: "1", min: -1.0, max: 1.0, description: relative gain 1 + k1 r^2 + k2 r^4 with r the distance from the principal point over the half diagonal}
    vignetting_k2: {value: 0.02, unit: "1", min: -1.0, max: 1.0, description: see vignetting_k1}
    black_level_dn: {value: 2.0, unit: DN, min: 0.0, max: 255.0, description: offset added before quantisation}
