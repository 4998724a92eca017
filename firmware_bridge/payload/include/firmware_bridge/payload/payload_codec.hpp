#pragma once
// Payload node protocol: the CAN node of a picking MAV that carries the
// gripper's rod switch, the electromagnet driver and the LIDAR-Lite v3.
// Our own protocol on classic CAN (11-bit ids, 1 Mbit/s on the aircraft);
// reference: docs/protocols/payload-node.md.
//
// Identifiers, relative to a configurable base (default 0x120):
//
//   | id       | direction     | name      | dlc | rate            |
//   |----------|---------------|-----------|-----|-----------------|
//   | base+0x0 | node -> host  | status    | 8   | 100 Hz          |
//   | base+0x1 | node -> host  | heartbeat | 8   | 1 Hz            |
//   | base+0x8 | host -> node  | magnet    | 2   | 10 Hz           |
//
// Status (little-endian):
//
//   | byte | field                | meaning                                              |
//   |------|----------------------|------------------------------------------------------|
//   | 0    | sequence             | +1 per status frame, wraps                           |
//   | 1    | flags                | bit0 rod switch closed, bit1 magnet energised,       |
//   |      |                      | bit2 new LIDAR sample since the last status,         |
//   |      |                      | bit3 magnet command timed out (magnet forced off);   |
//   |      |                      | bits 4..7 zero                                       |
//   | 2..3 | lidar_distance_cm    | u16, as the sensor's registers 0x0f/0x10 give it     |
//   | 4    | lidar_status         | 0 ok, 1 no return (invalid signal), 2 busy timeout,  |
//   |      |                      | 3 sensor not responding on I2C                       |
//   | 5    | last_command_seq     | sequence of the last magnet command applied          |
//   | 6..7 | node_time_ms         | u16, node clock, wraps every 65.536 s                |
//
// Heartbeat:
//
//   | byte | field        | meaning                                |
//   |------|--------------|----------------------------------------|
//   | 0..3 | uptime_ms    | u32 since node reset                   |
//   | 4    | state        | 0 booting, 1 running, 2 fault          |
//   | 5    | version      | protocol version, 1                    |
//   | 6..7 | rx_errors    | u16, frames to the node it rejected    |
//
// Magnet command: byte 0 sequence, byte 1 command (0 off, 1 on).
//
// CAN's own CRC protects each frame; the decoder still checks dlc, reserved
// bits and enumerations, and counts gaps in the status sequence.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <variant>

namespace firmware_bridge::payload {

inline constexpr std::uint8_t kProtocolVersion = 1;

//! A classic CAN frame as this codec sees it (transport-independent).
struct PayloadFrame {
  std::uint32_t id = 0;                //!< 11-bit identifier
  std::uint8_t dlc = 0;                //!< data length 0..8
  std::array<std::uint8_t, 8> data{};  //!< data bytes
};

//! The identifiers of one node.
struct PayloadIds {
  std::uint32_t base = 0x120;  //!< base identifier
  std::uint32_t status() const { return base + 0x0; }
  std::uint32_t heartbeat() const { return base + 0x1; }
  std::uint32_t magnet_command() const { return base + 0x8; }
};

enum class LidarStatus : std::uint8_t {
  kOk = 0,
  kNoReturn = 1,
  kBusyTimeout = 2,
  kNotResponding = 3
};

struct Status {
  std::uint8_t sequence = 0;                    //!< frame counter
  bool rod_switch_closed = false;               //!< rod shortened on contact
  bool magnet_on = false;                       //!< electromagnet energised
  bool lidar_fresh = false;                     //!< new LIDAR sample since last status
  bool command_timeout = false;                 //!< magnet forced off for lack of commands
  std::uint16_t lidar_distance_cm = 0;          //!< [cm]
  LidarStatus lidar_status = LidarStatus::kOk;  //!< LIDAR health
  std::uint8_t last_command_sequence = 0;       //!< last applied magnet command
  std::uint16_t node_time_ms = 0;               //!< node clock [ms], wraps
  friend bool operator==(const Status&, const Status&) = default;
};

enum class NodeState : std::uint8_t { kBooting = 0, kRunning = 1, kFault = 2 };

struct Heartbeat {
  std::uint32_t uptime_ms = 0;              //!< [ms] since reset
  NodeState state = NodeState::kBooting;    //!< node state
  std::uint8_t version = kProtocolVersion;  //!< protocol version
  std::uint16_t rx_errors = 0;              //!< frames the node rejected
  friend bool operator==(const Heartbeat&, const Heartbeat&) = default;
};

struct MagnetCommand {
  std::uint8_t sequence = 0;  //!< command counter
  bool on = false;            //!< energise the magnet
  friend bool operator==(const MagnetCommand&, const MagnetCommand&) = default;
};

PayloadFrame encode_status(const PayloadIds& ids, const Status& s);
PayloadFrame encode_heartbeat(const PayloadIds& ids, const Heartbeat& h);
PayloadFrame encode_magnet_command(const PayloadIds& ids, const MagnetCommand& c);

//! Why a frame was rejected.
enum class DecodeError { kUnknownId, kBadDlc, kBadValue };

using Message = std::variant<Status, Heartbeat, MagnetCommand>;

//! Decodes one frame of this node (any of the three messages).
std::variant<Message, DecodeError> decode(const PayloadIds& ids, const PayloadFrame& f);

//! Counters of a receiving side.
struct DecoderCounters {
  std::uint64_t status = 0;         //!< good status frames
  std::uint64_t heartbeats = 0;     //!< good heartbeats
  std::uint64_t commands = 0;       //!< good magnet commands
  std::uint64_t unknown_id = 0;     //!< frames for other ids
  std::uint64_t bad_dlc = 0;        //!< wrong length
  std::uint64_t bad_value = 0;      //!< reserved bits or unknown enumerations
  std::uint64_t lost_status = 0;    //!< gaps in the status sequence
  std::uint64_t lost_commands = 0;  //!< gaps in the command sequence
};

//! Stateful decoder that counts everything it rejects and sequence gaps.
class Decoder {
 public:
  explicit Decoder(PayloadIds ids = {}) : ids_(ids) {}
  //! Decodes a frame; nullopt if rejected (and counted).
  std::optional<Message> push(const PayloadFrame& f);
  const DecoderCounters& counters() const { return counters_; }

 private:
  PayloadIds ids_;
  DecoderCounters counters_;
  std::optional<std::uint8_t> last_status_seq_;
  std::optional<std::uint8_t> last_command_seq_;
};

}  // namespace firmware_bridge::payload
