#pragma once
// A scenario's fault schedule (the `faults:` list, docs/faults.md): each entry
// names a device, a kind, a start (a time `at_s`, or a condition `when:` on the
// truth such as {height_above_m: 6}), an optional `duration_s` (absent: to the
// end of the run) and the kind's parameters. Loading validates everything and
// names file, line and key on a mistake; an unknown kind lists the valid ones.
//
// The schedule is evaluated once per step against the truth (time, heights) and
// reports start and end events, through a callback and in a list, for the
// recorder and the injector (fault_injector.hpp) that applies them.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rig/faults/fault_kind.hpp"
#include "rig/scenario/scenario.hpp"

namespace rig::faults {

//! Which direction of a serial link a serial fault acts on.
enum class SerialDirection : std::uint8_t { both, to_driver, from_driver };
//! The state a stuck switch reports.
enum class StuckState : std::uint8_t { open, closed };

//! The parameters of one fault; only those of its kind are meaningful.
struct FaultParameters {
  double scale = 1.0;                                      //!< gnss_drift_scale [1]
  Eigen::Vector3d offset_ned_m = Eigen::Vector3d::Zero();  //!< gnss_jump [m, NED]
  double rate_m_s = 0.0;                                   //!< baro_drift_ramp [m/s]
  std::uint8_t switch_mask = 0;                            //!< foot_switch_stuck: bit i = switch i
  StuckState state = StuckState::closed;                   //!< *_switch_stuck
  double force_scale = 1.0;                                //!< weak_magnet [1]
  double probability = 0.0;  //!< serial_byte_loss/corruption, radio_loss [1]
  double latency_s = 0.0;    //!< serial_latency, radio_latency [s]
  SerialDirection direction = SerialDirection::both;         //!< serial_* faults
  int rotor = 0;                                             //!< motor_failure: rotor index 0..3
  double thrust_scale = 0.0;                                 //!< motor_failure [1]
  Eigen::Vector3d gust_world_m_s = Eigen::Vector3d::Zero();  //!< wind_gust [m/s, world]
  double rise_time_s = 0.0;                                  //!< wind_gust 1-cos rise [s]
  //! compass_failsafe: disturbance field along the body's down axis [G]; the
  //! default is well beyond the magnetometer's threshold (0.15 x 0.43 G).
  double field_gauss = kDefaultCompassDisturbanceGauss;
  //! camera_disconnect: the camera's name on its MAV ("bottom"), checked where it is bound.
  std::string camera{};
  static constexpr double kDefaultCompassDisturbanceGauss = 0.5;
};

//! When a fault starts: at a time, or the first step a condition holds.
struct FaultStart {
  std::optional<double> at_s{};            //!< simulated time [s]
  std::optional<double> height_above_m{};  //!< when the vehicle's true height exceeds [m]
  std::optional<double> height_below_m{};  //!< when it falls below [m] (after being above)
  std::string vehicle{};                   //!< whose height; the device's vehicle by default
};

struct Fault {
  std::string device{};       //!< as written, e.g. "mav1/fc", "world/wind"
  std::string vehicle{};      //!< "mav1"; empty for world devices
  std::string device_name{};  //!< "fc", "feet", ..., or "world/wind"
  FaultKind kind = FaultKind::gnss_outage;
  FaultStart start{};
  std::optional<double> duration_s{};  //!< none: to the end of the run
  FaultParameters parameters{};
  std::string where{};  //!< "FILE:LINE" of the entry
  //! The entry itself, for checks that need the run (a camera the MAV carries):
  //! their messages name file, line and key like the load's.
  std::optional<firmware_bridge::params::ParameterNode> node{};
};

enum class FaultPhase : std::uint8_t { start, end };

struct FaultEvent {
  double t_s = 0.0;       //!< simulated time of the step it happened in [s]
  std::size_t index = 0;  //!< the fault's index in the schedule
  std::string device{};   //!< the fault's device
  FaultKind kind = FaultKind::gnss_outage;
  FaultPhase phase = FaultPhase::start;
};

//! The truth a condition looks at, per vehicle.
struct VehicleHeight {
  std::string vehicle{};  //!< vehicle id
  double height_m = 0.0;  //!< true height of the feet above the ground plane [m]
};

std::string_view to_string(FaultPhase phase);

class FaultSchedule {
 public:
  FaultSchedule() = default;
  //! Validates the scenario's `faults:` list against its vehicles and sensor
  //! mode; throws firmware_bridge::params::ParameterError naming file and line.
  static FaultSchedule load(const scenario::Scenario& scenario);

  //! Validates one entry as load() does (kind, keys, device, start, parameters)
  //! against the scenario's vehicles and sensor mode; throws ParameterError.
  static Fault validate(const scenario::FaultEntry& entry, const scenario::Scenario& scenario);
  //! Appends a fault during a run (pending until its start); returns its index.
  std::size_t add(Fault fault);

  const std::vector<Fault>& faults() const { return faults_; }
  //! Checks every camera_disconnect on `device` ("mav1/cameras") against the cameras
  //! it carries; throws ParameterError (file, line, `camera`) naming them.
  void check_cameras(const std::string& device, const std::vector<std::string>& cameras) const;
  bool empty() const { return faults_.empty(); }

  //! Evaluates the schedule at `t_s` (monotonic); returns the events of this step
  //! (starts before ends, in schedule order) and passes each to the callback.
  const std::vector<FaultEvent>& step(double t_s, std::span<const VehicleHeight> heights);
  //! Ends every active fault at `t_s` (the end of the run); returns those events.
  const std::vector<FaultEvent>& finish(double t_s);

  //! True while fault `index` acts.
  bool active(std::size_t index) const { return states_.at(index).phase == Phase::active; }
  //! Indices of the faults acting now, in schedule order.
  std::vector<std::size_t> active_indices() const;
  //! When fault `index` started, if it has.
  std::optional<double> started_at_s(std::size_t index) const { return states_.at(index).start_s; }
  //! Every event so far.
  const std::vector<FaultEvent>& history() const { return history_; }
  //! Adds a listener called for every event as it happens (e.g. the recorder's
  //! fault_event); listeners are called in the order they were added.
  void add_event_listener(std::function<void(const FaultEvent&)> f) {
    listeners_.push_back(std::move(f));
  }

 private:
  enum class Phase : std::uint8_t { pending, active, done };
  struct State {
    Phase phase = Phase::pending;
    std::optional<double> start_s{};
    bool was_above = false;  // for height_below_m: the vehicle has been above it
  };
  void emit(double t_s, std::size_t index, FaultPhase phase);

  std::vector<Fault> faults_;
  std::vector<State> states_;
  std::vector<FaultEvent> step_events_;
  std::vector<FaultEvent> history_;
  std::vector<std::function<void(const FaultEvent&)>> listeners_;
};

}  // namespace rig::faults
