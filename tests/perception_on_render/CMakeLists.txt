# The autonomy's perception evaluated on the rig's rendered images: a test may
# use both sides (the programs never include each other).
hilrig_test(NAME perception_on_render_test
  SOURCES detection_envelope_test.cpp
  DEPENDS autonomy_perception rig_render ${OpenCV_LIBS}
  LABELS unit
  TIMEOUT 600)
