#pragma once
// Writes the configuration a `rig run` hands to each autonomy process: the
// virtual devices' paths, the MAV's DJI registration, the field frame and the
// downlink address, in the same format as on the aircraft
// (autonomy/app/autonomy_config.hpp).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rig/scenario/scenario.hpp"

namespace rig::app {

struct FieldOrigin {
  double latitude_deg = 0, longitude_deg = 0, height_m = 0, x_bearing_deg = 90;
};

//! What the rig created for one MAV's autonomy.
struct AutonomyDevices {
  std::filesystem::path fc_device{};    //!< the flight controller's pty
  std::uint32_t fc_baud = 0;            //!< its line rate (models/devices/flight_controller.yaml)
  double control_period_s = 0.02;       //!< the scenario's control period: one step per period
  std::filesystem::path feet_device{};  //!< the foot-switch bridge's pty
  std::vector<std::pair<std::string, std::string>> cameras{};  //!< (name, stream URI)
  //! mission treasure_hunt: (models/cameras file stem, stream URI) of the colour camera
  std::optional<std::pair<std::string, std::string>> picking_camera{};
  bool synchronous_perception = false;  //!< lockstep: every frame before its control step
  std::uint16_t downlink_port = 0;      //!< the MAV's port at the rig's radio relay
  std::uint64_t mission_seed = 1;       //!< seeds the mission's random choices
  double max_flight_time_s = 600;       //!< the autonomy's flight-time guard
  std::optional<std::uint16_t> corrections_port{};  //!< where it listens for GNSS corrections
  std::optional<std::string>
      payload_bus{};  //!< picking MAV: the payload node's bus, as a host opens it
};

//! The YAML text.
std::string autonomy_config_yaml(const scenario::VehicleSetup& vehicle,
                                 const std::filesystem::path& models_dir,
                                 const AutonomyDevices& devices, const FieldOrigin& field);

}  // namespace rig::app
