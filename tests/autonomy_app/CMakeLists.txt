hilrig_test(NAME autonomy_app_test
  SOURCES gnss_correction_test.cpp
  DEPENDS autonomy_app
  LABELS unit)
