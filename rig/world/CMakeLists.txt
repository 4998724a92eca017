# rig_world: the ODE world (ground, arena objects, materials, wind, contacts,
# truth stream), the MBZIRC landing vehicle on its figure-eight track and the
# treasure-hunt arena (disks, moving bases, drop box).
hilrig_module(NAME rig_world
  SOURCES
    src/wind.cpp
    src/world_params.cpp
    src/world.cpp
    src/figure_eight_track.cpp
    src/speed_schedule.cpp
    src/landing_vehicle.cpp
    src/disks.cpp
    src/treasure_hunt_arena.cpp
  DEPENDS firmware_bridge_params PkgConfig::ODE Eigen3::Eigen)
