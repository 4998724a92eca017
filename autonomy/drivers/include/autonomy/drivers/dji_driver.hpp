#pragma once
// Driver for the DJI N1 flight controller of the Matrice 100 (DJI OPEN
// protocol, Onboard-SDK 3.x behaviour): handshake (version, activation,
// broadcast frequency), control authority, arm and tasks with their ACK codes,
// movement control streamed at 50 Hz on session 0, decoded broadcasts with
// flight-controller timestamps, lost-authority detection, timeouts with clear
// errors, and reconnection after a serial hang-up.
//
// Layers: the port (dji_port.hpp) owns the bytes and the clock; this class
// owns sessions, SEQ, pending requests and link state; the codec
// (firmware_bridge/dji) owns the bytes' meaning. Requests block the caller
// (polling the port meanwhile, so broadcasts keep flowing); poll() does the
// rest and never blocks.
//
//   DjiDriver fc(port, config);
//   if (auto r = fc.handshake(); !r) { log(r.message); }
//   fc.obtain_control(); fc.take_off();
//   fc.set_movement(mpc_command);          // resent every control period by poll()
//   while (running) { port.wait(1ms); fc.poll(); ... fc.latest() ... }

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/drivers/dji_driver_config.hpp"
#include "autonomy/drivers/dji_port.hpp"
#include "firmware_bridge/dji/aes.hpp"
#include "firmware_bridge/dji/messages.hpp"
#include "firmware_bridge/dji/parser.hpp"

namespace autonomy::drivers {

//! Why a request failed.
enum class DjiError : std::uint8_t {
  none,           //!< success
  timeout,        //!< no ACK in time
  refused,        //!< ACK with a failure code (see DjiResult::code)
  disconnected,   //!< the port hung up (or is not open)
  write_failed,   //!< the port refused the bytes
  no_session,     //!< all sessions 2-31 busy
  bad_reply,      //!< ACK payload malformed
  not_activated,  //!< activation has not succeeded yet
};

//! Outcome of a request; converts to true on success.
struct DjiResult {
  DjiError error = DjiError::none;  //!< what went wrong
  std::uint16_t code = 0;           //!< ACK code, when one arrived
  std::string message;              //!< human-readable, names the command
  explicit operator bool() const { return error == DjiError::none; }
};

//! What the version reply told.
struct DjiVersionInfo {
  bool activated = false;         //!< code 0x0000
  std::uint32_t version_crc = 0;  //!< firmware CRC
  std::string serial;             //!< serial number
  std::string name;               //!< raw name
  std::string hardware;           //!< e.g. "M100"
  std::uint32_t firmware = 0;     //!< e.g. 0x03010A00
};

//! One decoded broadcast with its times.
struct DjiBroadcast {
  firmware_bridge::dji::FlightData data;  //!< items present per data.flag
  double fc_time_s = 0;                   //!< flight-controller time (ticks / 400 + ns)
  std::chrono::nanoseconds received{};    //!< port clock at decoding
};

//! Link statistics.
struct DjiDriverCounters {
  std::uint64_t broadcasts = 0;      //!< 02:00 decoded
  std::uint64_t bad_broadcasts = 0;  //!< 02:00 with a malformed payload
  std::uint64_t movement_sent = 0;   //!< 01:03 written
  std::uint64_t acks = 0;            //!< ACKs matched to a request
  std::uint64_t stray_acks = 0;      //!< ACKs for no pending request
  std::uint64_t timeouts = 0;        //!< requests that timed out
  std::uint64_t hangups = 0;         //!< hang-ups seen
  std::uint64_t reconnects = 0;      //!< successful reopen + handshake
  std::uint64_t lost_authority = 0;  //!< 02:01 pushes
  std::uint64_t unknown_frames = 0;  //!< frames with an unknown command
};

class DjiDriver {
 public:
  //! `port` must outlive the driver. Throws std::invalid_argument for a bad app key.
  DjiDriver(DjiPort& port, DjiDriverConfig config);

  // ---- requests (block up to their timeout, polling meanwhile) ----------------
  //! Version query; fills `info` on success.
  DjiResult query_version(DjiVersionInfo* info = nullptr);
  //! Activation with the configured app id (needs a version reply first).
  DjiResult activate();
  //! Broadcast frequency command (codes per item, 5 = keep).
  DjiResult set_broadcast_frequency(const std::array<std::uint8_t, 16>& codes);
  //! Version, activation, frequency: what the SDK does on start-up.
  DjiResult handshake();
  //! Obtains control authority (needs the RC in F).
  DjiResult obtain_control();
  //! Gives control back to the RC.
  DjiResult release_control();
  //! Arms (true) or disarms the motors.
  DjiResult arm(bool on);
  //! Take-off task.
  DjiResult take_off();
  //! Landing task.
  DjiResult land();
  //! Go-home task.
  DjiResult go_home();

  // ---- streaming ------------------------------------------------------------------
  //! Sets the movement command that poll() sends every control period.
  void set_movement(const firmware_bridge::dji::MovementControl& command);
  //! Stops streaming (the aircraft brakes and hovers after its timeout).
  void stop_movement();
  //! Sends one movement command now; false if the port refused it.
  bool send_movement(const firmware_bridge::dji::MovementControl& command);

  // ---- loop --------------------------------------------------------------------------
  //! Reads and dispatches what arrived, sends due movement control, notes hang-ups.
  void poll();
  //! Polls for `duration`, waiting on the port in between.
  void spin_for(std::chrono::nanoseconds duration);
  //! After a hang-up: reopens (rate-limited) and redoes the handshake. Does not
  //! re-obtain control: that is the caller's decision.
  DjiResult ensure_connected();

  // ---- state ---------------------------------------------------------------------------
  //! The latest broadcast (items merged over frames; flag = items ever seen).
  const std::optional<DjiBroadcast>& latest() const { return latest_; }
  //! Called for each decoded broadcast.
  void on_broadcast(std::function<void(const DjiBroadcast&)> f) { on_broadcast_ = std::move(f); }
  //! Called when the aircraft reports lost authority.
  void on_lost_authority(std::function<void()> f) { on_lost_authority_ = std::move(f); }
  //! True while this computer holds control authority (as far as the driver knows).
  bool has_authority() const { return authority_; }
  //! True if authority was taken away (push) since the last obtain_control().
  bool authority_lost() const { return authority_lost_; }
  //! True while the port is open.
  bool connected() const { return connected_; }
  //! True once activation succeeded on this connection.
  bool activated() const { return activated_; }
  //! True if no broadcast arrived for broadcast_timeout_s.
  bool broadcast_stale() const;
  //! Version info of the last successful query.
  const std::optional<DjiVersionInfo>& version() const { return version_; }
  const DjiDriverCounters& counters() const { return counters_; }
  const firmware_bridge::dji::ParserCounters& parser_counters() const { return parser_.counters(); }

 private:
  struct Pending {
    bool active = false;
    bool done = false;
    std::uint16_t seq = 0;
    std::vector<std::uint8_t> reply;
  };

  DjiResult request(const char* what, std::uint8_t set, std::uint8_t id,
                    std::span<const std::uint8_t> payload, double timeout_s,
                    std::vector<std::uint8_t>& reply);
  DjiResult code_request(const char* what, std::uint8_t set, std::uint8_t id,
                         std::span<const std::uint8_t> payload, double timeout_s,
                         std::uint16_t success_code);
  DjiResult task(const char* what, firmware_bridge::dji::TaskCommand command);
  bool write_frame(const firmware_bridge::dji::FrameBytes& frame);
  void handle(const firmware_bridge::dji::FrameView& frame);
  void handle_broadcast(std::span<const std::uint8_t> payload);
  void hang_up();
  firmware_bridge::dji::Encryption request_encryption() const;
  const firmware_bridge::dji::AesEcb* request_cipher() const;

  DjiPort& port_;
  DjiDriverConfig config_;
  std::optional<firmware_bridge::dji::AesEcb> cipher_;
  firmware_bridge::dji::FrameParser parser_;
  std::array<Pending, firmware_bridge::dji::kMaxSession + 1> pending_{};
  std::uint16_t seq_ = 0;
  std::uint8_t task_seq_ = 0;

  bool connected_ = true;
  bool activated_ = false;
  bool authority_ = false;
  bool authority_lost_ = false;
  std::optional<DjiVersionInfo> version_;
  std::optional<DjiBroadcast> latest_;
  std::optional<firmware_bridge::dji::MovementControl> movement_;
  std::chrono::nanoseconds next_movement_{};
  std::chrono::nanoseconds last_reopen_attempt_{};
  bool reopen_attempted_ = false;

  std::function<void(const DjiBroadcast&)> on_broadcast_;
  std::function<void()> on_lost_authority_;
  DjiDriverCounters counters_;
};

//! Name of an error, for messages.
const char* to_string(DjiError e);

}  // namespace autonomy::drivers
