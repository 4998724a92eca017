hilrig_test(NAME autonomy_missions_test
  SOURCES landing_mission_test.cpp
  DEPENDS autonomy_missions
  LABELS unit)

hilrig_test(NAME autonomy_treasure_hunt_test
  SOURCES treasure_hunt_mission_test.cpp relative_servo_test.cpp
  DEPENDS autonomy_missions
  LABELS unit)
