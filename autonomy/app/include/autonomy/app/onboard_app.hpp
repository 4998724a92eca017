#pragma once
// The onboard program: drivers, mission state machine and MPC around one
// event loop. Time is the flight controller's: the control step (50 Hz unless
// configured otherwise) runs on the broadcast that closes each control period
// (StepTrigger), after draining every other input, and ends with exactly one
// movement-control frame (the rig's lockstep clock waits for it). Requests to
// the flight controller (control authority, take-off, rotors off) go out inside
// the step, before that frame. Periodic work (downlink, logs) is scheduled in
// flight-controller time (OnboardSchedule). The step's parts take inputs and
// return outputs: step_inputs.hpp, flight_time_limit.hpp, command_composition.hpp,
// downlink_composer.hpp.
// SIGINT/SIGTERM: hover, release control authority, exit.

#include <atomic>
#include <deque>
#include <memory>
#include <optional>

#include "autonomy/app/autonomy_config.hpp"
#include "autonomy/app/downlink_composer.hpp"
#include "autonomy/app/fc_clock_port.hpp"
#include "autonomy/app/fc_state.hpp"
#include "autonomy/app/flight_time_limit.hpp"
#include "autonomy/app/gnss_correction.hpp"
#include "autonomy/app/periodic_schedule.hpp"
#include "autonomy/app/step_trigger.hpp"
#include "autonomy/app/target_tracker.hpp"
#include "autonomy/app/treasure_hunt_runner.hpp"
#include "autonomy/drivers/dji_driver.hpp"
#include "autonomy/drivers/dji_serial_port.hpp"
#include "autonomy/drivers/foot_switch_driver.hpp"
#include "autonomy/drivers/payload_node_driver.hpp"
#include "autonomy/missions/landing_mission.hpp"
#include "autonomy/planning/mpc.hpp"
#include "firmware_bridge/field_frame/field_frame.hpp"
#include "firmware_bridge/telemetry/downlink.hpp"
#include "firmware_bridge/transport/event_loop.hpp"
#include "firmware_bridge/transport/udp_endpoint.hpp"

namespace autonomy::app {

class OnboardApp {
 public:
  //! Loads every parameter file the configuration needs; throws ParameterError.
  explicit OnboardApp(AutonomyConfig config);
  ~OnboardApp();

  //! Runs until the mission ends or a stop is requested. Exit code: 0 mission
  //! finished or stopped on request, 1 failure (no flight controller, lost link).
  int run();
  //! Async-signal-safe: asks run() to stop.
  static void request_stop() { stop_requested_ = true; }

 private:
  //! A control step that fell due: the period and the broadcast state closing it.
  struct DueStep {
    ControlPeriod period;
    FcState state;
  };

  bool connect();
  void make_treasure_hunt();
  void on_broadcast(const drivers::DjiBroadcast& b);
  void control_step(const DueStep& step);
  //! The treasure hunt's step (mission: treasure_hunt) in place of the landing's.
  void hunt_step(const DueStep& step, FcState s);
  void finish_step(const DueStep& step, const FcState& s, const missions::MissionOutputs& out);
  std::optional<missions::TargetEstimate> track_target(FcState& s);
  void log_periodic(const DueWork& due, const FcState& s, const missions::MissionOutputs& out);
  void read_corrections();
  void carry_out(missions::FcRequest r);
  void send_downlink(const FcState& s, const missions::MissionOutputs& out);
  void log(const std::string& line) const;
  std::string payload_summary() const;
  void shutdown();

  AutonomyConfig config_;
  firmware_bridge::params::ParameterNode fc_params_;  // models/devices/flight_controller.yaml
  firmware_bridge::field_frame::FieldFrame field_;
  drivers::DjiSerialPort serial_;
  FcClockPort clock_port_;
  drivers::DjiDriver driver_;
  StepTrigger step_trigger_;
  OnboardSchedule schedule_;
  FlightTimeLimit flight_time_limit_;
  planning::Mpc mpc_;
  missions::LandingMission mission_;
  firmware_bridge::transport::EventLoop loop_;
  std::unique_ptr<drivers::FootSwitchDriver> feet_;
  std::unique_ptr<drivers::PayloadNodeDriver> payload_;             // none without `payload_node:`
  std::unique_ptr<TargetTracker> tracker_;                          // none without cameras
  std::unique_ptr<TreasureHuntRunner> hunt_;                        // mission: treasure_hunt
  std::vector<firmware_bridge::payload::Status> payload_statuses_;  // since the last step
  std::optional<missions::TargetEstimate> last_target_;
  std::optional<firmware_bridge::transport::UdpEndpoint> downlink_;
  std::optional<firmware_bridge::transport::UdpAddress> downlink_to_;
  std::optional<DownlinkComposer> downlink_composer_;  // with the downlink
  std::unique_ptr<GnssCorrection> correction_;         // none without `corrections:`
  std::optional<firmware_bridge::transport::UdpEndpoint> corrections_socket_;

  std::deque<DueStep> due_steps_;
  planning::AttitudeCommand last_command_{};
  bool finished_ = false;
  bool height_correction_logged_ = false;  // "visual height correction starts" logged
  static std::atomic<bool> stop_requested_;
};

}  // namespace autonomy::app
