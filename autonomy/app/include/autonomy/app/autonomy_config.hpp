#pragma once
// The autonomy's configuration: one YAML file naming the devices (by path or
// address), the aircraft's DJI registration, the field frame, the mission and
// the downlink, plus command-line flags that override single entries. The
// binary opens exactly what this names; it never knows whether a rig or an
// aircraft is on the other end.
//
//   vehicle: mav1
//   models: /path/to/models            # parameter files (defaults next to the binary's source)
//   flight_controller: {device: /dev/ttyUSB0, app_id: 1022384, app_key: <64 hex>}
//                      # baud: optional, default the N1's (models/devices/flight_controller.yaml)
//   control_period_s: 0.02        # optional: one movement-control frame per period, a whole
//                                 # number of broadcast periods (default: the driver's, ibid.)
//   foot_switches: {device: /dev/ttyACM0}          # optional
//   field: {latitude_deg: 24.4539, longitude_deg: 54.3773, height_m: 5, x_bearing_deg: 90}
//   mission: landing                                # landing | hover_test | treasure_hunt
//   picking_camera: {name: picking_colour, uri: "stream://unix:/run/rig/mav1/picking.sock"}
//                                                   # treasure_hunt: the colour camera (a
//                                                   # file in models/cameras) and its stream
//   downlink: udp:127.0.0.1:14550                   # optional, 5 Hz telemetry
//   corrections: udp:127.0.0.1:14561                # optional: listen here for the base
//                                                   # station's GNSS corrections (1 Hz)
//   payload_node: {bus: udp:127.0.0.1:29536}        # optional (picking MAV): the payload
//                                                   # node's CAN bus (socketcan:can0 on board)
//   cameras:                                        # optional; names from
//   models/autonomy/perception.yaml
//     - {name: bottom, uri: "stream://unix:/run/rig/mav1/bottom.sock"}
//     - {name: front, uri: "stream://tcp:192.168.1.20:7001"}
//   perception: {synchronous: false}                # true: every frame before the step (lockstep
//   rigs) max_flight_time_s: 600                          # safety: land after this long in the air

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/app/target_tracker.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::app {

struct AutonomyConfig {
  std::string vehicle = "mav1";
  std::filesystem::path models_dir{};
  std::string fc_device{};
  std::optional<std::uint32_t> fc_baud{};  //!< none: the N1's rate from its parameters
  std::uint32_t app_id = 0;
  std::string app_key_hex{};
  std::optional<std::string> foot_switch_device{};
  double field_latitude_deg = 0;
  double field_longitude_deg = 0;
  double field_height_m = 0;
  double field_x_bearing_deg = 90;
  std::string mission = "landing";
  //! Seeds the mission's random choices (the treasure hunt's spiral starts); none: the
  //! mission file's exploration_seed. The rig writes one derived from the scenario's seed.
  std::optional<std::uint64_t> mission_seed{};
  std::optional<std::string> downlink{};      //!< udp:HOST:PORT
  std::optional<std::string> corrections{};   //!< udp:HOST:PORT to listen on for GNSS corrections
  std::optional<std::string> payload_bus{};   //!< the payload node's CAN bus (udp: or socketcan:)
  std::vector<CameraStreamConfig> cameras{};  //!< the landing pattern's cameras
  std::optional<CameraStreamConfig> picking_camera{};  //!< treasure_hunt: models/cameras name
  bool perception_synchronous = false;                 //!< see TargetTracker
  double max_flight_time_s = 600;
  std::optional<double> control_period_s{};  //!< none: the driver's (flight_controller.yaml)
  bool verbose = false;                      //!< log state and position once a second (--verbose)

  //! Loads and validates; throws firmware_bridge::params::ParameterError naming file, line, key.
  static AutonomyConfig load(const std::filesystem::path& file);
  //! Checks cross-field rules after command-line overrides; throws std::invalid_argument.
  void validate() const;
};

}  // namespace autonomy::app
