hilrig_module(NAME basestation_app
  SOURCES src/station_config.cpp src/correction_averager.cpp src/station_app.cpp
  DEPENDS firmware_bridge_gnss firmware_bridge_gnss_driver firmware_bridge_telemetry
          firmware_bridge_transport firmware_bridge_params Eigen3::Eigen)

hilrig_program(NAME basestation SOURCES src/main.cpp DEPENDS basestation_app firmware_bridge_program CLI11::CLI11)
