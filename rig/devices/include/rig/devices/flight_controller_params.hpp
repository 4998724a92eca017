#pragma once
// Parameters of the emulated N1 (models/devices/flight_controller.yaml) and
// the per-scenario settings (app registration, injected activation result).

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "firmware_bridge/dji/messages.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::devices {

//! Loaded from models/devices/flight_controller.yaml.
struct FlightControllerParams {
  std::string serial_number;                //!< 10 printable characters
  std::string version_name;                 //!< version reply name
  std::uint32_t version_crc = 0;            //!< version reply CRC
  std::uint32_t firmware_version = 0;       //!< value activation must echo
  std::uint32_t api_level = 2;              //!< activation API level accepted
  double baud_rate = 230400;                //!< [Bd]
  double reply_latency_s = 0.001;           //!< request to ACK [s]
  std::size_t max_frame_size = 1023;        //!< largest LEN accepted
  double movement_timeout_s = 0.5;          //!< brake and hover after this silence [s]
  double takeoff_complete_height_m = 1.2;   //!< take-off reports in air above this [m]
  double liftoff_height_m = 0.3;            //!< standby to in air above this own height [m]
  double takeoff_timeout_s = 10;            //!< take-off gives up after [s]
  double finishing_landing_s = 1.5;         //!< touchdown to standby [s]
  std::uint8_t go_home_min_gps_health = 3;  //!< needed for go home
  double max_tilt_rad = 0;                  //!< roll/pitch limit [rad]
  double max_vertical_velocity_m_s = 4;     //!< climb limit [m/s]
  double max_yaw_rate_rad_s = 0;            //!< yaw-rate limit [rad/s]
  double max_horizontal_velocity_m_s = 10;  //!< per axis [m/s]
  double max_height_m = 120;                //!< height command limit [m]
  double max_position_offset_m = 50;        //!< per axis [m]
  //! A compass disturbance lasting this long engages the compass failsafe [s].
  double compass_failsafe_debounce_s = 0.5;
  //! A consistent field for this long ends it [s].
  double compass_recovery_s = 1.0;
  //! Scale of the broadcast's raw magnetometer item (6) [counts/G].
  double magnetometer_counts_per_gauss = 1000;
  //! Default broadcast rate of each item [Hz] (0, 1, 10, 50 or 100).
  std::array<unsigned, firmware_bridge::dji::kBroadcastItems> default_rates_hz{};

  //! Reads the file's root node; throws ParameterError naming file, line and key.
  static FlightControllerParams load(const firmware_bridge::params::ParameterNode& root);
  //! Reads a file.
  static FlightControllerParams load_file(const std::filesystem::path& path);
};

//! What a scenario decides about this aircraft.
struct FlightControllerScenario {
  std::uint32_t app_id = 0;  //!< app id registered for this aircraft
  std::string app_key_hex;   //!< its 64-hex-digit key (for encrypted frames)
  //! Forces the activation answer (e.g. no_internet) to exercise error paths.
  std::optional<firmware_bridge::dji::ActivationResult> forced_activation_result;
  bool already_activated = false;  //!< version reply says activated from the start
};

}  // namespace rig::devices
