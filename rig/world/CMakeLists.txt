# rig_world: the ODE world (ground, arena objects, materials, wind, contacts,
# truth stream) and the MBZIRC landing vehicle on its figure-eight track.
hilrig_module(NAME rig_world
  SOURCES
    src/wind.cpp
    src/world_params.cpp
    src/world.cpp
    src/figure_eight_track.cpp
    src/speed_schedule.cpp
    src/landing_vehicle.cpp
    src/disks.cpp
  DEPENDS firmware_bridge_params PkgConfig::ODE Eigen3::Eigen)
