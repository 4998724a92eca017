# rig_vehicle: the DJI Matrice 100 in the ODE world (rotors, motor lag, drag,
# battery, landing feet with switches and magnets) and the emulated N1 inner
# loop with its take-off, landing and go-home tasks.
hilrig_module(NAME rig_vehicle
  SOURCES
    src/matrice100_params.cpp
    src/rotor_mixer.cpp
    src/battery.cpp
    src/flight_controller.cpp
    src/matrice100.cpp
  DEPENDS rig_world firmware_bridge_params Eigen3::Eigen)
