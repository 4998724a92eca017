hilrig_test(NAME autonomy_estimation_test
  SOURCES constant_velocity_test.cpp target_filter_test.cpp visual_height_test.cpp
  DEPENDS autonomy_estimation
  LABELS unit)
