# The flight controller's fused estimate as an outcome model (rig/sensors/fused_navigation.hpp).
# Facts: shared/spec/devices.md (attitude accuracy about 0.5 deg, velocity about 0.2 m/s).
position_time_constant_s: {value: 1.0, unit: s, min: 0.0, max: 30.0, description: lag of the fused position behind the GNSS solution (assumption)}
height_time_constant_s: {value: 0.3, unit: s, min: 0.0, max: 10.0, description: lag of the fused height behind the barometer (assumption)}
velocity_sigma_m_s: {value: 0.1, unit: m/s, min: 0.0, max: 2.0, description: stationary velocity error per axis (2 sigma about the 0.2 m/s DJI quotes)}
velocity_time_s: {value: 2.0, unit: s, min: 0.01, max: 100.0, description: correlation time of the velocity error (assumption)}
attitude_sigma_rad: {value: 0.0087, unit: rad, min: 0.0, max: 0.1, description: stationary attitude error per axis (0.5 deg)}
attitude_time_s: {value: 10.0, unit: s, min: 0.01, max: 1000.0, description: correlation time of the attitude error (assumption)}
satellites_for_health_1: {value: 6, unit: count, min: 4, max: 20, description: fewest satellites for GPS health 1 in the broadcast (assumption)}
satellites_for_health_5: {value: 10, unit: count, min: 5, max: 30, description: satellites for GPS health 5 (assumption)}
gnss_epoch_rate_hz: {value: 5.0, unit: Hz, min: 0.1, max: 20.0, description: GNSS solutions per second the N1 fuses (u-blox class receiver at 5 Hz)}
