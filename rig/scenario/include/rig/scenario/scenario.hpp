#pragma once
// A scenario (models/scenarios/*.yaml): the arena, the vehicles with their
// flight-controller registration and autonomy mission, the landing vehicle,
// wind, the fault schedule, the time limit, the clock and the seed. Loading
// validates everything and names file, line and key on any mistake, so a bad
// scenario fails before any process starts (exit code 2 in `rig run`).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/clock/clock_mode.hpp"

namespace rig::scenario {

//! The RC mode switch of a flight controller.
enum class RcSwitch : std::uint8_t { p, a, f };

struct FlightControllerSetup {
  std::uint32_t app_id = 0;        //!< app id registered with DJI for this aircraft
  std::string app_key_hex{};       //!< 64 hex digits
  RcSwitch rc_mode = RcSwitch::f;  //!< RC switch at the start
};

struct VehicleSetup {
  std::string id{};     //!< e.g. "mav1"; names the device folder and the child process
  std::string model{};  //!< models/vehicles/<model>.yaml
  std::string role{};   //!< "landing" or "picking"
  Eigen::Vector3d start_p_world_m = Eigen::Vector3d::Zero();  //!< start position, field frame [m]
  double start_yaw_rad = 0.0;  //!< start heading about +z from field x [rad]
  FlightControllerSetup flight_controller{};
  std::string mission{};       //!< the autonomy's mission for this vehicle
  bool start_autonomy = true;  //!< false: the devices wait for an external onboard PC
  //! Picking role: the rig's end of the payload node's CAN bus, "udp-hub:HOST:PORT" or
  //! "socketcan:IFNAME"; empty: a CAN-over-UDP hub on a free loopback port.
  std::string payload_bus{};
};

struct LandingVehicleSetup {
  bool enabled = false;
  std::optional<double> start_s_m{};  //!< arc length along the track; none: drawn from the seed
};

struct WindSetup {
  Eigen::Vector3d steady_world_m_s = Eigen::Vector3d::Zero();  //!< steady wind [m/s]
  double gust_std_m_s = 0.0;  //!< horizontal gust standard deviation [m/s]
  double gust_correlation_time_s = 2.0;
};

//! What the flight controller's broadcast carries: truth (`ideal`) or the N1's
//! estimate from the sensor error models of rig/sensors (`realistic`).
enum class SensorMode : std::uint8_t { ideal, realistic };

//! One entry of the fault schedule, kept as written; the fault module validates kinds.
struct FaultEntry {
  std::string device{};
  std::string kind{};
  firmware_bridge::params::ParameterNode node;  //!< the whole entry, for parameters and messages
};

struct Scenario {
  std::string name{};
  std::string description{};
  std::filesystem::path file{};
  std::string arena{};  //!< models/arenas/<arena>.yaml
  std::uint64_t seed = 0;
  clock::ClockMode clock{};
  double time_limit_s = 0.0;
  double control_period_s = 0.02;  //!< lockstep period (the autonomy's 50 Hz step)
  double reply_timeout_s = 0.5;    //!< lockstep bounded wait for each reply (wall clock)
  //! Paced clocks: further behind the wall clock than this, cameras skip exposures [s].
  double late_threshold_s = 0.025;
  LandingVehicleSetup landing_vehicle{};
  WindSetup wind{};
  SensorMode sensors = SensorMode::realistic;  //!< `sensors:` key; realistic when absent
  std::vector<VehicleSetup> vehicles{};
  std::vector<FaultEntry> faults{};
  //! `disks:` key: models/arenas/<disks>.yaml placed in the world (e.g. treasure_hunt_disks);
  //! empty: none.
  std::string disks{};
  //! `treasure_hunt:` key: models/arenas/<name>.yaml, the Challenge 3 arena generator
  //! (rig/world/treasure_hunt_arena.hpp); the seed picks one of its layouts. Empty: none.
  std::string treasure_hunt{};
  //! `judge:` key, how the run is scored (rig/app/judge.hpp): "landing", "survival" or
  //! "treasure_hunt"; when absent: treasure_hunt with a treasure-hunt arena, landing with
  //! the landing vehicle, else survival.
  std::string judge{};
  bool basestation = false;  //!< `basestation:` key: run the base station (corrections)
  //! `expected_outcome:` key: the outcome the scenario is written to end with (a
  //! regression scenario's statement: landed, completed, aborted, timeout, time_limit or
  //! crashed); empty: none.
  std::string expected_outcome{};
  //! `radio:` map overriding models/devices/radio.yaml (latency_s, loss_probability, queue_limit);
  //! validated where the relay is made.
  std::optional<firmware_bridge::params::ParameterNode> radio{};

  //! Loads and validates; throws firmware_bridge::params::ParameterError.
  static Scenario load(const std::filesystem::path& file);
};

}  // namespace rig::scenario
