hilrig_test(NAME rig_world_test
  SOURCES wind_test.cpp figure_eight_track_test.cpp speed_schedule_test.cpp world_test.cpp ray_cast_test.cpp
          landing_vehicle_test.cpp disks_test.cpp treasure_hunt_arena_test.cpp
  DEPENDS rig_world test_support
  LABELS unit)
