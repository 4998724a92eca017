# Target and height estimation (paper Sec. 5.1 and 5.3): constant-velocity
# target filter fed by both cameras, visual height correction.
hilrig_module(NAME autonomy_estimation
  SOURCES
    src/constant_velocity.cpp
    src/target_filter.cpp
    src/visual_height.cpp
    src/laser_height.cpp
    src/estimation_params.cpp
  DEPENDS firmware_bridge_params Eigen3::Eigen)
