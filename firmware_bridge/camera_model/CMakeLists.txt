# One description of a camera for both ends: lens models (equidistant fisheye,
# radial-tangential pinhole) with projection and unprojection, the mount on the
# body, resolution and pixel format, loaded from models/cameras/*.yaml. The rig's
# renderer and the autonomy's perception both use it.
hilrig_module(NAME firmware_bridge_camera_model
  SOURCES src/lens.cpp src/mount.cpp src/camera_description.cpp
  DEPENDS firmware_bridge_camera firmware_bridge_params Eigen3::Eigen)
# As the renderer, whose lens code this was, is compiled: neither errno nor
# floating-point traps are read, so its ray tables keep the same code and bits.
target_compile_options(firmware_bridge_camera_model PRIVATE -fno-math-errno -fno-trapping-math)
