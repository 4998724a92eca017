hilrig_module(NAME autonomy_missions
  SOURCES src/landing_mission.cpp src/landing_mission_params.cpp src/relative_servo.cpp
          src/object_list.cpp src/exploration_pattern.cpp
          src/treasure_hunt_mission.cpp src/treasure_hunt_params.cpp
  DEPENDS autonomy_planning firmware_bridge_params)
