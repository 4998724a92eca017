hilrig_module(NAME autonomy_missions
  SOURCES src/landing_mission.cpp src/landing_mission_params.cpp
  DEPENDS autonomy_planning firmware_bridge_params)
