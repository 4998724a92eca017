# Camera renderer: lens models, scene of plain data, per-pixel ray casting onto
# the (mostly planar) arena, and the sensor's imperfections. Independent of the
# world simulation: an adapter feeds it poses.
hilrig_module(NAME rig_render
  SOURCES
    src/lens.cpp
    src/camera_config.cpp
    src/appearance.cpp
    src/scene.cpp
    src/renderer.cpp
    src/sensor_effects.cpp
    src/camera_faults.cpp
  DEPENDS firmware_bridge_params Eigen3::Eigen)
