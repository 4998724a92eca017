#pragma once
// The Matrice 100's N1 flight controller (FC 3.1.10.0) as seen from its API
// UART: bytes in, timestamped bytes out, simulated time from the caller, the
// aircraft behind a FlightControllerVehicle. It answers the version query and
// activation, grants control authority only with the RC switch in F (and
// revokes it with the lost-authority push when the switch leaves F), runs arm,
// take-off, landing and go-home with the real ACK codes and flight-status
// transitions, clamps movement control to the M100's limits and brakes to a
// hover when it stops, and broadcasts flight data at the configured rates
// with 1/400 s timestamps. ACKs are stamped reply_latency_s after the request.
//
//   // rig side, every physics step:
//   emulator.receive(bytes_from_pty, t_ns);
//   emulator.step(t_ns);
//   emulator.pop_due(t_ns, out);  // write out[i].bytes to the pty
//
// Protocol reference: docs/protocols/dji-open.md.

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "firmware_bridge/dji/aes.hpp"
#include "firmware_bridge/dji/messages.hpp"
#include "firmware_bridge/dji/parser.hpp"
#include "rig/devices/flight_controller_params.hpp"
#include "rig/devices/flight_controller_vehicle.hpp"

namespace rig::devices {

//! Bytes to put on the wire at simulated time t_ns.
struct TimedBytes {
  std::int64_t t_ns = 0;            //!< when the first byte leaves [ns]
  std::vector<std::uint8_t> bytes;  //!< one frame
};

//! What the emulator saw and did, for reports.
struct FlightControllerCounters {
  std::uint64_t requests = 0;               //!< frames decoded into a known command
  std::uint64_t acks_sent = 0;              //!< ACK frames queued
  std::uint64_t acks_resent = 0;            //!< repeated request answered from the cache
  std::uint64_t broadcasts_sent = 0;        //!< 02:00 frames queued
  std::uint64_t lost_authority_pushes = 0;  //!< 02:01 frames queued
  std::uint64_t unknown_commands = 0;       //!< unknown set/id or malformed payload
  std::uint64_t undecodable_encrypted = 0;  //!< AES frames that decrypted to nonsense (wrong key)
  std::uint64_t unexpected_acks = 0;        //!< ACK frames from the computer
  std::uint64_t not_activated = 0;          //!< control commands before activation (ignored)
  std::uint64_t movement_accepted = 0;      //!< movement control applied
  std::uint64_t movement_ignored = 0;       //!< without authority or with non-finite numbers
  std::uint64_t movement_clamped = 0;       //!< applied after clamping to a limit
  std::uint64_t movement_timeouts = 0;      //!< brake-and-hover after silence
  std::uint64_t data_to_mobile = 0;         //!< 00:FE frames (dropped: no mobile app)
  std::uint64_t virtual_rc = 0;             //!< 05:00 frames
  std::uint64_t compass_failsafes = 0;      //!< times the compass failsafe engaged
  std::uint64_t refused_in_failsafe = 0;    //!< obtain-control requests refused meanwhile
};

//! Optional hooks that see what the emulator does, e.g. for the run's
//! recording (rig/record/run_recording.hpp). Called synchronously; they must
//! not call back into the emulator.
struct FlightControllerObserver {
  //! A flight-data broadcast as queued for the wire, stamped `t_ns` [ns].
  std::function<void(const firmware_bridge::dji::FlightData&, std::int64_t t_ns)> broadcast;
  //! A movement-control frame accepted at `t_ns` [ns], as received (before
  //! clamping); `clamped` if a value was clamped to a limit.
  std::function<void(const firmware_bridge::dji::MovementControl&, bool clamped, std::int64_t t_ns)>
      movement;
};

class FlightControllerEmulator {
 public:
  //! `vehicle` must outlive the emulator; `t0_ns` is the simulated start time.
  //! Throws std::invalid_argument if the scenario's app key is not 64 hex digits.
  FlightControllerEmulator(FlightControllerParams params, FlightControllerScenario scenario,
                           FlightControllerVehicle& vehicle, std::int64_t t0_ns = 0);

  //! Bytes that arrived from the onboard computer at simulated time t_ns.
  void receive(std::span<const std::uint8_t> bytes, std::int64_t t_ns);
  //! Advances the N1's logic and broadcast schedule to t_ns (monotonic).
  void step(std::int64_t t_ns);
  //! Moves the outputs stamped at or before t_ns into `out`, in time order.
  std::size_t pop_due(std::int64_t t_ns, std::vector<TimedBytes>& out);
  //! Time of the earliest queued output, if any.
  std::optional<std::int64_t> next_output_ns() const;

  //! True after a successful activation.
  bool activated() const { return activated_; }
  //! True while the onboard computer holds control authority.
  bool has_authority() const { return authority_; }
  //! The compass failsafe: when the vehicle's magnetometer reports an
  //! inconsistent field (FcVehicleState::magnetometer_disturbed) for longer than
  //! compass.failsafe_debounce_s, the N1 leaves GPS mode for ATTI. At that step
  //! it revokes the computer's authority (02:01 push, as when the RC switch
  //! leaves F), holds level attitude and height in the air (drifting with the
  //! wind), and answers obtain-control with 0x0006 (needs F / GPS mode) until
  //! the field has been consistent for compass.recovery_s; authority is not given
  //! back by itself.
  bool compass_failsafe() const { return compass_failsafe_; }
  //! The flight status the N1 reports.
  firmware_bridge::dji::FlightStatus flight_status() const { return status_; }
  //! Current broadcast rate of each item [Hz].
  const std::array<unsigned, firmware_bridge::dji::kBroadcastItems>& broadcast_rates_hz() const {
    return rates_hz_;
  }
  const FlightControllerCounters& counters() const { return counters_; }
  //! Installs hooks (empty functions are skipped); replaces earlier ones.
  void set_observer(FlightControllerObserver observer) { observer_ = std::move(observer); }
  const firmware_bridge::dji::ParserCounters& parser_counters() const { return parser_.counters(); }

 private:
  struct CachedAck {
    bool valid = false;
    std::uint16_t seq = 0;
    std::vector<std::uint8_t> bytes;
  };

  void handle(const firmware_bridge::dji::FrameView& frame, std::int64_t t_ns);
  void dispatch(const firmware_bridge::dji::Message& m, const firmware_bridge::dji::FrameHeader& h,
                std::int64_t t_ns);
  void reply(const firmware_bridge::dji::FrameHeader& request,
             std::span<const std::uint8_t> payload, std::int64_t t_ns);
  void reply_code(const firmware_bridge::dji::FrameHeader& request, std::uint16_t code,
                  std::int64_t t_ns);
  void enqueue(std::int64_t t_ns, std::span<const std::uint8_t> bytes);
  std::uint16_t next_seq() { return push_seq_++; }

  std::uint16_t on_activate(const firmware_bridge::dji::ActivateRequest& r);
  std::uint16_t on_frequency(const firmware_bridge::dji::BroadcastFrequency& f);
  std::uint16_t on_authority(const firmware_bridge::dji::ControlAuthorityRequest& r);
  std::uint16_t on_task(const firmware_bridge::dji::TaskRequest& r);
  std::uint16_t on_arm(const firmware_bridge::dji::ArmRequest& r);
  void on_movement(const firmware_bridge::dji::MovementControl& m, std::int64_t t_ns);

  void update_compass(const FcVehicleState& s, std::int64_t t_ns);
  void set_compass_failsafe(bool on);
  void update_authority(const FcVehicleState& s, std::int64_t t_ns);
  void revoke_authority(std::int64_t t_ns);
  void update_status(const FcVehicleState& s, std::int64_t t_ns);
  void update_movement_timeout(std::int64_t t_ns);
  void run_broadcasts(const FcVehicleState& s, std::int64_t t_ns);
  firmware_bridge::dji::FlightData make_broadcast(const FcVehicleState& s, std::int64_t tick_ns,
                                                  std::uint16_t flag) const;
  bool airborne_status() const;

  FlightControllerParams params_;
  FlightControllerScenario scenario_;
  FlightControllerVehicle& vehicle_;
  std::optional<firmware_bridge::dji::AesEcb> cipher_;
  firmware_bridge::dji::FrameParser parser_;
  std::deque<TimedBytes> out_;
  std::array<CachedAck, firmware_bridge::dji::kMaxSession + 1> acks_{};
  std::uint16_t push_seq_ = 0;

  bool activated_ = false;
  bool authority_ = false;
  bool virtual_rc_enabled_ = false;
  firmware_bridge::dji::FlightStatus status_ = firmware_bridge::dji::FlightStatus::standby;
  std::int64_t status_since_ns_ = 0;
  std::optional<std::int64_t> last_movement_ns_;
  bool braked_after_timeout_ = false;
  std::uint8_t last_mode_byte_ = 0;
  bool compass_failsafe_ = false;
  bool failsafe_handled_ = true;
  std::int64_t compass_state_since_ns_ = 0;  // when the disturbed flag last changed
  bool compass_disturbed_ = false;           // the last sample's flag

  std::array<unsigned, firmware_bridge::dji::kBroadcastItems> rates_hz_{};
  std::int64_t t0_ns_ = 0;
  std::int64_t now_ns_ = 0;
  std::uint64_t tick_index_ = 0;

  FlightControllerCounters counters_;
  FlightControllerObserver observer_;
};

}  // namespace rig::devices
