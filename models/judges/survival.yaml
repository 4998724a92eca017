# How rig run scores a run without a goal (bench scenarios, rig/app/judge.hpp,
# SurvivalJudge): it completes when the time limit is reached with nothing crashed.
crash_tilt_deg: {value: 70.0, unit: deg, min: 10, max: 180, description: "a MAV tilted beyond this once airborne has crashed"}
