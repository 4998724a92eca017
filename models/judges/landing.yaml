# How rig run scores a landing (rig/app/judge.hpp, LandingJudge). The platform's
# size comes from the arena (models/arenas/<arena>.yaml, landing_vehicle.platform_box_m).
crash_tilt_deg: {value: 70.0, unit: deg, min: 10, max: 180, description: "a MAV tilted beyond this once airborne has crashed (the M100 cannot recover from it)"}
touchdown_min_closed_switches: {value: 2, unit: "1", min: 1, max: 8, description: "touchdown: the first time at least this many foot switches are closed over the platform"}
landed_min_closed_switches: {value: 4, unit: "1", min: 1, max: 8, description: "landed: rotors off with at least this many foot switches closed"}
platform_height_tolerance_m: {value: 0.1, unit: m, min: 0.0, max: 2.0, description: "on the platform: the body origin above the platform's top minus this"}
