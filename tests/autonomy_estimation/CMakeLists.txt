hilrig_test(NAME autonomy_estimation_test
  SOURCES constant_velocity_test.cpp target_filter_test.cpp visual_height_test.cpp
  DEPENDS autonomy_estimation
  LABELS unit)

# The laser height correction against the rig's LIDAR and barometer models.
hilrig_test(NAME autonomy_laser_height_test
  SOURCES laser_height_test.cpp
  DEPENDS autonomy_estimation rig_sensors
  LABELS unit)
