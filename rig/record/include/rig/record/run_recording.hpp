#pragma once
// The recording of one `rig run`: RUN/run.mcap with a JSON-schema channel per
// stream (docs/recording.md lists topics and schemas):
//
// | topic                          | schema                | rate                        |
// |--------------------------------|-----------------------|-----------------------------|
// | /truth/<mav>                   | rig.MavTruth          | truth_rate_hz (50 Hz)       |
// | /truth/landing_platform        | rig.PlatformTruth     | truth_rate_hz               |
// | /fc/<mav>/broadcast            | rig.FcBroadcast       | every 02:00 push (100 Hz)   |
// | /fc/<mav>/movement             | rig.FcMovement        | every accepted 01:03 frame  |
// | /devices/<mav>/fc, .../feet    | rig.DeviceCounters    | counters_rate_hz (1 Hz)     |
// | /mission/<mav>/downlink        | rig.Downlink          | as received (5 Hz)          |
// | /mission/<mav>/events          | rig.MissionEvent      | state changes and events    |
// | /faults                        | rig.FaultEvent        | as the schedule fires       |
// | /payload/<mav> (picking MAVs)  | rig.PayloadTruth      | truth_rate_hz               |
//
// and, after those, the same run in Foxglove's schemas (rig/record/foxglove_view.hpp:
// /tf, /scene, /paths/<mav>, /log, and /cameras/<mav>/<camera> when asked for).
//
// Every channel is declared when the recording is opened, so a killed run's
// file declares them all. Times are simulated (log time = publish time);
// nothing from the wall clock goes in, so two lockstep runs that see the same
// simulation write the same bytes.
//
// The downlink is the one input whose arrival is not tied to simulated time
// (a UDP datagram sent after the autonomy's reply): its messages are stamped
// with their own flight-controller time and held for `downlink_hold_s` of
// simulated time, then written in (time, vehicle, seq) order, so the order of
// the file does not depend on when the rig happened to read the socket.
// finish() ends the recording at the end of the run: later calls are ignored
// (the rig keeps stepping while the autonomies shut down; that is not part of
// the run) and held messages younger than the hold are dropped and counted.
//
//   rig run ...; see rig/app/src/run_session.cpp for the calls.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firmware_bridge/dji/messages.hpp"
#include "firmware_bridge/telemetry/downlink.hpp"
#include "firmware_bridge/transport/virtual_serial_device.hpp"
#include "rig/devices/flight_controller_emulator.hpp"
#include "rig/devices/foot_switch_emulator.hpp"
#include "rig/record/foxglove_view.hpp"
#include "rig/record/json_text.hpp"
#include "rig/record/recorder.hpp"
#include "rig/vehicle/matrice100.hpp"
#include "rig/world/landing_vehicle.hpp"

namespace rig::record {

//! The recording's file name inside the run folder.
inline constexpr const char* kRunRecordingFile = "run.mcap";

//! A picking MAV's payload at one time (rig/app fills it from the payload node, the
//! LIDAR and the gripper; the recording does not know those classes).
struct PayloadSample {
  bool magnet_commanded = false;
  bool magnet_on = false;
  std::string held{};  //!< empty: holding nothing
  bool rod_switch_closed = false;
  double rod_length_m = 0.0;
  bool bus_off = false;
  int lidar_distance_cm = 0;
  bool lidar_return = false;
  bool lidar_sunlight = false;
  std::optional<double> lidar_true_range_m{};
  std::uint64_t status_sent = 0, magnet_commands = 0, command_timeouts = 0, rejected = 0,
                dropped_bus_off = 0;
};

//! Tunables (models/record/recorder.yaml: `recorder` and `run_recording`).
struct RunRecordingOptions {
  RecorderOptions recorder;                          //!< the MCAP writer
  std::uint64_t truth_period_ns = 20'000'000;        //!< truth sample period [ns]
  std::uint64_t counters_period_ns = 1'000'000'000;  //!< device counter period [ns]
  std::uint64_t downlink_hold_ns = 100'000'000;      //!< hold of downlink messages [ns]
  FoxgloveViewOptions foxglove;                      //!< the Foxglove channels
};

//! Reads models_dir/record/recorder.yaml; throws firmware_bridge::params::ParameterError.
RunRecordingOptions load_run_recording_options(const std::filesystem::path& models_dir);

//! Writes one run's recording. Not thread-safe.
class RunRecording {
 public:
  //! Creates `file` and declares every channel for `mavs` (vehicle ids, in
  //! scenario order) and, if `landing_platform`, the platform. `views` gives the
  //! MAVs' cameras for the Foxglove channels (same order; empty: no cameras).
  //! Throws std::system_error.
  RunRecording(const std::filesystem::path& file, const RunRecordingOptions& options,
               const std::vector<std::string>& mavs, bool landing_platform,
               std::vector<MavView> views = {});
  ~RunRecording();
  RunRecording(const RunRecording&) = delete;
  RunRecording& operator=(const RunRecording&) = delete;

  //! Truth of `mav` at `t_ns` [ns]; written if a truth sample is due.
  void mav_truth(std::int64_t t_ns, std::string_view mav, const vehicle::Matrice100& body);
  //! Truth of the landing platform at `t_ns`; written if due.
  void platform_truth(std::int64_t t_ns, const world::LandingVehicle& vehicle);
  //! A picking MAV's payload at `t_ns`; written if a truth sample is due (ignored for a
  //! MAV whose view had no payload).
  void payload(std::int64_t t_ns, std::string_view mav, const PayloadSample& sample);

  //! Hooks for `mav`'s emulated N1: every broadcast it queues and every
  //! movement-control frame it accepts (FlightControllerEmulator::set_observer).
  //! The recording must outlive the emulator's use of them.
  devices::FlightControllerObserver fc_observer(std::string_view mav);
  //! A flight-data push of `mav`'s N1 stamped `t_ns` (what fc_observer calls).
  void fc_broadcast(std::string_view mav, const firmware_bridge::dji::FlightData& data,
                    std::int64_t t_ns);
  //! An accepted movement-control frame (what fc_observer calls).
  void fc_movement(std::string_view mav, const firmware_bridge::dji::MovementControl& command,
                   bool clamped, std::int64_t t_ns);

  //! Traffic and error counters of `mav`'s flight controller and its link; written if due.
  void fc_counters(std::int64_t t_ns, std::string_view mav,
                   const devices::FlightControllerEmulator& fc,
                   const firmware_bridge::transport::VirtualSerialDevice& link);
  //! Traffic counters of `mav`'s foot-switch bridge and its link; written if due.
  void feet_counters(std::int64_t t_ns, std::string_view mav,
                     const devices::FootSwitchEmulator& feet,
                     const firmware_bridge::transport::VirtualSerialDevice& link);

  //! A decoded downlink datagram (held, see above); unknown vehicles are counted.
  void downlink(const firmware_bridge::telemetry::DownlinkMessage& message);

  //! A fault of the schedule changed phase (e.g. "begin", "end") at `t_ns` on
  //! `device` (e.g. "mav1/lidar"); `kind` names the fault (e.g. "low_range").
  void fault_event(std::int64_t t_ns, std::string_view device, std::string_view kind,
                   std::string_view phase);

  //! The scene's static shapes for Foxglove's 3D panel (once, at the start).
  void scene(const SceneGeometry& geometry);
  //! A frame camera `camera` (index in its MavView) of `mav` exposed at `t_ns`;
  //! recorded when camera images are on and one is due.
  void camera_frame(std::int64_t t_ns, std::string_view mav, std::size_t camera,
                    const ImageView& image);

  //! Simulated time reached `t_ns`: releases held downlink messages and lets
  //! the writer close the chunk of the past second. Call once per period.
  void advance_to(std::int64_t t_ns);

  //! Ends the recording at `t_end_ns`: summary and footer; idempotent.
  void finish(std::int64_t t_end_ns);
  //! True until finish().
  bool recording() const { return !finished_; }

  //! What was written, as a JSON object for result.json's "recording":
  //! {"file", "messages": {topic: n}, "message_count", "chunks", "bytes",
  //!  "write_errors", "downlink_dropped_at_end", "downlink_unknown_vehicle",
  //!  "camera_images_failed"}.
  std::string summary_json() const;
  //! The writer's counters.
  const RecorderStats& stats() const { return recorder_.stats(); }
  //! Lets `tap` see every channel and message as it is written (Recorder::set_tap).
  void set_tap(RecorderTap* tap) { recorder_.set_tap(tap); }

 private:
  struct Mav {
    std::string id{};
    ChannelId truth = 0, broadcast = 0, movement = 0, fc_counters = 0, feet_counters = 0,
              downlink = 0, events = 0, payload = 0;
    std::uint64_t truth_due_ns = 0, fc_counters_due_ns = 0, feet_counters_due_ns = 0,
                  payload_due_ns = 0;
    std::string mission_state{};  // last state written to events
  };
  struct Held {
    std::uint64_t t_ns;
    std::size_t mav;
    firmware_bridge::telemetry::DownlinkMessage message;
  };

  Mav* find(std::string_view mav);
  static bool due(std::int64_t t_ns, std::uint64_t period_ns, std::uint64_t& due_ns);
  void write(ChannelId channel, std::uint64_t t_ns);
  void write_downlink(Mav& m, std::uint64_t t_ns,
                      const firmware_bridge::telemetry::DownlinkMessage& message);
  void release(std::uint64_t up_to_ns);

  std::filesystem::path file_;
  RunRecordingOptions options_;
  Recorder recorder_;
  std::vector<Mav> mavs_;
  std::vector<std::string> topics_;  // by channel id
  ChannelId platform_ = 0, faults_ = 0;
  std::uint64_t platform_due_ns_ = 0;
  std::vector<Held> held_;
  std::uint64_t downlink_dropped_at_end_ = 0, downlink_unknown_vehicle_ = 0;
  bool finished_ = false;
  JsonText json_;
  std::unique_ptr<FoxgloveView> foxglove_;  // after every rig channel
};

}  // namespace rig::record
