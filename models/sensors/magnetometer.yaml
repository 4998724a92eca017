# Magnetometer error model (rig/sensors/magnetometer.hpp).
field_ned_gauss: {value: [0.33, 0.01, 0.27], unit: G, min: -1.0, max: 1.0, description: Earth field at the arena in NED (Abu Dhabi about 0.43 G total at 40 deg inclination; assumption from the world magnetic model)}
noise_density_gauss_sqrt_hz: {value: 4.0e-4, unit: G/sqrt(Hz), min: 0.0, max: 0.1, description: white noise density}
hard_iron_sigma_gauss: {value: 0.01, unit: G, min: 0.0, max: 0.5, description: sigma of the residual hard-iron bias per axis after calibration}
disturbance_threshold: {value: 0.15, unit: '1', min: 0.01, max: 2.0, description: relative departure of the measured field magnitude from the Earth field taken as a compass disturbance (assumption)}
