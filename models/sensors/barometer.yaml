# Barometer error model (rig/sensors/barometer.hpp). Facts: shared/spec/devices.md.
noise_pa: {value: 1.0, unit: Pa, min: 0.0, max: 100.0, description: white pressure noise RMS per sample (about 8 cm at sea level)}
drift_random_walk_m_sqrt_s: {value: 0.033, unit: m/sqrt(s), min: 0.0, max: 1.0, description: random-walk density of the altitude drift (1 m RMS after 15 min; the paper saw about 1 m per flight)}
ground_effect_offset_m: {value: -0.3, unit: m, min: -5.0, max: 5.0, description: altitude error from rotor downwash with the MAV on the ground (assumption; sign as overpressure under the rotors)}
ground_effect_height_m: {value: 2.0, unit: m, min: 0.1, max: 20.0, description: height above ground at which the ground effect has faded linearly to zero (ArduPilot SITL)}
sea_level_pressure_pa: {value: 101325.0, unit: Pa, min: 80000.0, max: 120000.0, description: ISA sea-level pressure of the day}
sea_level_temperature_k: {value: 288.15, unit: K, min: 230.0, max: 330.0, description: ISA sea-level temperature of the day}
