# Camera renderer: cameras from firmware_bridge/camera_model, scene of plain data, per-pixel ray casting onto
# the (mostly planar) arena, and the sensor's imperfections. Independent of the
# world simulation: an adapter feeds it poses.
hilrig_module(NAME rig_render
  SOURCES
    src/camera_config.cpp
    src/appearance.cpp
    src/scene.cpp
    src/treasure_hunt.cpp
    src/renderer.cpp
    src/sensor_effects.cpp
    src/camera_faults.cpp
    src/camera_device.cpp
  DEPENDS firmware_bridge_params firmware_bridge_camera firmware_bridge_camera_model Eigen3::Eigen)

hilrig_benchmark(NAME bench_render SOURCES bench/bench_render.cpp DEPENDS rig_render)
if(TARGET bench_render)
  target_compile_definitions(bench_render PRIVATE HILRIG_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
endif()

# render_frame: renders one scene to PNG files (image and labels), for people to look at.
hilrig_program(NAME render_frame SOURCES tools/render_frame.cpp DEPENDS rig_render ${OpenCV_LIBS} CLI11::CLI11)
target_include_directories(render_frame PRIVATE ${OpenCV_INCLUDE_DIRS})

# The renderer neither reads errno nor traps on floating-point exceptions; telling
# the compiler so lets it keep the inner loops free of branches.
target_compile_options(rig_render PRIVATE -fno-math-errno -fno-trapping-math)
