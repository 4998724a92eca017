# Mechanical contact switches: the foot micro switches and the gripper's rod switch
# (rig/sensors/contact_switch.hpp).
bounce_duration_s: {value: 0.004, unit: s, min: 0.0, max: 0.05, description: chatter after each change of contact (micro switches bounce for 1-5 ms; assumption)}
bounce_toggle_rate_hz: {value: 1500.0, unit: 1/s, min: 0.0, max: 100000.0, description: rate of random toggles of the output while bouncing (assumption)}
