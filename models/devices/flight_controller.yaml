# Emulated DJI N1 flight controller of the Matrice 100 (flight-controller
# firmware 3.1.10.0) as the Onboard-SDK 3.x sees it over its UART, and the
# autonomy's driver for it. Facts: shared/spec/dji-open-protocol.md,
# shared/spec/devices.md; protocol reference: docs/protocols/dji-open.md.
# Each parameter: value, unit, min, max, description (linted by tests/params).

identity:
  serial_number: {value: "0A1B2C3D4E", unit: text, description: 10 printable characters sent in the version reply}
  version_name: {value: "SDK-v1.0 BETA M100-03.01.01.00", unit: text, description: 32-byte version name; the SDK reads hardware M100 and firmware 3.1.10.0 from it}
  version_crc: {value: 1246702364, unit: "1", min: 16843009, max: 4294967295, description: firmware CRC in the version reply (0x4A4F2B1C; must have no zero byte)}
  firmware_version: {value: 50399744, unit: "1", min: 0, max: 4294967295, description: firmware version the activation must echo (0x03010A00 = 3.1.10.0)}
  api_level: {value: 2, unit: "1", min: 1, max: 10, description: activation API level the SDK 3.x sends}

serial:
  baud_rate: {value: 230400, unit: Bd, min: 9600, max: 921600, description: UART rate of the N1 API port (8N1)}
  reply_latency_s: {value: 0.001, unit: s, min: 0.0, max: 0.1, description: delay from the last byte of a request to the first byte of its ACK; an instant reply can stall the real SDK}
  max_frame_size: {value: 1023, unit: byte, min: 16, max: 1023, description: largest LEN the N1 accepts}

control:
  movement_timeout_s: {value: 0.5, unit: s, min: 0.05, max: 10.0, description: after this long without movement control the aircraft brakes and hovers}
  takeoff_complete_height_m: {value: 0.9, unit: m, min: 0.2, max: 5.0, description: height above take-off at which the take-off task reports in air (below the N1's 1.2 m take-off target, which its height hold approaches from below)}
  liftoff_height_m: {value: 0.3, unit: m, min: 0.0, max: 5.0, description: "under movement control from standby the N1 reports in air once its own height above take-off exceeds this with no foot in contact: it decides from its estimate, not from a landing gear tipping on its pads (assumed; the vehicle's in_air_height_m)"}
  takeoff_timeout_s: {value: 10.0, unit: s, min: 1.0, max: 60.0, description: a take-off still on the ground after this long falls back to standby}
  finishing_landing_s: {value: 1.5, unit: s, min: 0.0, max: 10.0, description: time in finishing-landing after touchdown before motors stop and standby}
  go_home_min_gps_health: {value: 3, unit: "1", min: 0, max: 5, description: GPS health needed to accept go home}

limits:
  max_tilt_deg: {value: 30.0, unit: deg, min: 5.0, max: 35.0, description: roll and pitch command limit (SDK docs 30, 3.x headers 35)}
  max_vertical_velocity_m_s: {value: 4.0, unit: m/s, min: 0.5, max: 5.0, description: climb and descent command limit (docs 4, 3.x headers 5)}
  max_yaw_rate_deg_s: {value: 100.0, unit: deg/s, min: 10.0, max: 150.0, description: yaw-rate command limit (docs 100, some wrappers 150)}
  max_horizontal_velocity_m_s: {value: 10.0, unit: m/s, min: 1.0, max: 22.0, description: horizontal velocity command limit per axis}
  max_height_m: {value: 120.0, unit: m, min: 5.0, max: 500.0, description: height command limit above take-off}
  max_position_offset_m: {value: 50.0, unit: m, min: 1.0, max: 1000.0, description: position-offset command limit per axis}

# The compass failsafe (the paper's Challenge 1 trial 2: extra shielding disturbed
# the magnetometer and the N1 refused autonomous mode). The N1 judges its compass
# from the magnetometer (models/sensors/magnetometer.yaml, disturbance_threshold);
# the debounce and recovery times are assumptions (DJI does not publish them).
compass:
  failsafe_debounce_s: {value: 0.5, unit: s, min: 0.0, max: 30.0, description: an inconsistent field for this long engages the compass failsafe (ATTI; authority revoked and refused); shorter spikes (noise) are ignored}
  recovery_s: {value: 1.0, unit: s, min: 0.0, max: 60.0, description: a consistent field for this long ends the failsafe (back to GPS mode; authority may be obtained again)}
  magnetometer_counts_per_gauss: {value: 1000.0, unit: counts/G, min: 1.0, max: 30000.0, description: scale of the raw int16 magnetometer broadcast item 6 (assumption 1 count = 1 mG; the OSDK calls it raw)}

# Broadcast rates before any frequency command; each must be 0, 1, 10, 50 or 100.
broadcast_default_rates:
  time_hz: {value: 100, unit: Hz, min: 0, max: 100, description: item 0 timestamp}
  quaternion_hz: {value: 100, unit: Hz, min: 0, max: 100, description: item 1 attitude quaternion}
  acceleration_hz: {value: 100, unit: Hz, min: 0, max: 100, description: item 2 acceleration}
  velocity_hz: {value: 100, unit: Hz, min: 0, max: 100, description: item 3 velocity}
  angular_rate_hz: {value: 100, unit: Hz, min: 0, max: 100, description: item 4 angular rate}
  position_hz: {value: 100, unit: Hz, min: 0, max: 100, description: item 5 GPS position and height}
  magnetometer_hz: {value: 0, unit: Hz, min: 0, max: 100, description: item 6 magnetometer}
  rc_hz: {value: 50, unit: Hz, min: 0, max: 100, description: item 7 RC channels}
  gimbal_hz: {value: 50, unit: Hz, min: 0, max: 100, description: item 8 gimbal}
  flight_status_hz: {value: 10, unit: Hz, min: 0, max: 100, description: item 9 flight status}
  battery_hz: {value: 1, unit: Hz, min: 0, max: 100, description: item 10 battery}
  control_device_hz: {value: 0, unit: Hz, min: 0, max: 100, description: item 11 control device}

# The autonomy's driver (autonomy/drivers/dji_driver).
driver:
  ack_timeout_s: {value: 0.1, unit: s, min: 0.005, max: 5.0, description: time to wait for an ACK before reporting a timeout}
  activation_timeout_s: {value: 1.0, unit: s, min: 0.01, max: 30.0, description: time to wait for the activation ACK (the aircraft asks the DJI server)}
  control_period_s: {value: 0.02, unit: s, min: 0.005, max: 0.2, description: movement-control send period (50 Hz)}
  broadcast_timeout_s: {value: 0.2, unit: s, min: 0.01, max: 5.0, description: no broadcast for this long marks the link stale}
  reconnect_interval_s: {value: 0.2, unit: s, min: 0.01, max: 10.0, description: delay between reopen attempts after a hang-up}
  frequency_codes: {value: [4, 4, 4, 4, 4, 4, 0, 3, 0, 2, 1, 2, 5, 5, 5, 5], unit: code, description: "broadcast frequency command sent at handshake, one code per item slot (0 off, 1 = 1 Hz, 2 = 10 Hz, 3 = 50 Hz, 4 = 100 Hz, 5 keep)"}
