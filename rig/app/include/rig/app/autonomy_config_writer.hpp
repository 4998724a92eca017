#pragma once
// Writes the configuration a `rig run` hands to each autonomy process: the
// virtual devices' paths, the MAV's DJI registration, the field frame and the
// downlink address, in the same format as on the aircraft
// (autonomy/app/autonomy_config.hpp).

#include <cstdint>
#include <filesystem>
#include <string>

#include "rig/scenario/scenario.hpp"

namespace rig::app {

struct FieldOrigin {
  double latitude_deg = 0, longitude_deg = 0, height_m = 0, x_bearing_deg = 90;
};

//! The YAML text.
std::string autonomy_config_yaml(const scenario::VehicleSetup& vehicle,
                                 const std::filesystem::path& models_dir,
                                 const std::filesystem::path& fc_device,
                                 const std::filesystem::path& feet_device, const FieldOrigin& field,
                                 std::uint16_t downlink_port);

}  // namespace rig::app
