#pragma once
// Typed messages of the DJI OPEN protocol as the Matrice 100 (FC 3.1.10.0)
// speaks it. Each request knows its command set and id; each payload encodes
// into a stack Payload and decodes from untrusted bytes with an exact length
// check (nullopt on any mismatch). Little-endian, packed.
//
//   set:id | request payload                             | reply (ACK payload)
//   -------+---------------------------------------------+----------------------------
//   00:00  | 1 byte 0 (VersionQuery)                     | VersionReply (49 bytes)
//   00:01  | u32 app id, u32 api level, u32 fw, 32 bundle | u16 ActivationResult
//   00:10  | 16 frequency codes (slots 0-11 used)         | u16 0 ok / 1 parameter error
//   00:FE  | <= 100 bytes to the mobile app               | none
//   01:00  | 1 byte: 1 obtain / 0 release                 | u16 ControlAuthorityAck
//   01:01  | u8 task seq, u8 TaskCommand                  | u16 TaskAck
//   01:03  | u8 mode, 4 x float32                         | none (session 0)
//   01:05  | 1 byte: 1 arm / 0 disarm                     | u16 ArmAck
//   02:00  | push: FlightData (u16 flag + items)          | -
//   02:01  | push: 1 byte 0x04 lost control authority     | -
//   05:00  | 1 byte VirtualRcSettings / 64 byte VirtualRcData (told apart by length)
//   05:01  | 64 byte VirtualRcData (decoded only: DJI's documented id, SDK <= 3.1)
//
// VersionReply: u16 code (0 activated, 0xFF01 not), u32 version CRC, 11 bytes
// serial (10 printable + NUL), 32 bytes name "SDK-v1.0 BETA M100-03.01.01.00".

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>

#include "firmware_bridge/dji/byte_io.hpp"
#include "firmware_bridge/dji/frame.hpp"

namespace firmware_bridge::dji {

struct FrameView;

//! Command sets and ids.
namespace cmd {
inline constexpr std::uint8_t kSetActivation = 0x00;
inline constexpr std::uint8_t kSetControl = 0x01;
inline constexpr std::uint8_t kSetBroadcast = 0x02;
inline constexpr std::uint8_t kSetVirtualRc = 0x05;
inline constexpr std::uint8_t kIdVersion = 0x00;
inline constexpr std::uint8_t kIdActivate = 0x01;
inline constexpr std::uint8_t kIdFrequency = 0x10;
inline constexpr std::uint8_t kIdToMobile = 0xFE;
inline constexpr std::uint8_t kIdControlAuthority = 0x00;
inline constexpr std::uint8_t kIdTask = 0x01;
inline constexpr std::uint8_t kIdMovement = 0x03;
inline constexpr std::uint8_t kIdArm = 0x05;
inline constexpr std::uint8_t kIdFlightData = 0x00;
inline constexpr std::uint8_t kIdLostAuthority = 0x01;
inline constexpr std::uint8_t kIdVirtualRc = 0x00;
//! Virtual RC channel data as DJI's Virtual RC Protocol page and SDK <= 3.1
//! send it; SDK 3.3+ sends it as 05:00. Decoded, never sent.
inline constexpr std::uint8_t kIdVirtualRcData = 0x01;
}  // namespace cmd

// ---- ACK codes -------------------------------------------------------------

//! Version reply code.
inline constexpr std::uint16_t kVersionActivated = 0x0000;
inline constexpr std::uint16_t kVersionNotActivated = 0xFF01;

enum class ActivationResult : std::uint16_t {
  success = 0,
  parameter_error = 1,
  encode_error = 2,
  new_device = 3,
  dji_go_not_connected = 4,
  no_internet = 5,
  server_refused = 6,
  access_level_error = 7,
  sdk_version_error = 8,
};
enum class FrequencyAck : std::uint16_t { ok = 0, parameter_error = 1 };
enum class ControlAuthorityAck : std::uint16_t {
  rc_not_in_f_mode = 0x0000,
  released = 0x0001,
  obtained = 0x0002,
  obtain_in_progress = 0x0003,
  release_in_progress = 0x0004,
  needs_f_mode = 0x0006,
};
enum class TaskAck : std::uint16_t { failed = 0x0001, started = 0x0002 };
enum class ArmAck : std::uint16_t { ok = 0, needs_control = 1, already_in_state = 2, in_air = 3 };

//! A bare u16 ACK payload.
struct AckCode {
  std::uint16_t code = 0;  //!< the ACK code
  void encode(ByteWriter& w) const { w.put(code); }
  //! At least two bytes; the SDK reads control-set codes by their low byte.
  static std::optional<AckCode> decode(std::span<const std::uint8_t> payload);
  bool operator==(const AckCode&) const = default;
};

// ---- requests ----------------------------------------------------------------

struct VersionQuery {
  static constexpr std::uint8_t kSet = cmd::kSetActivation, kId = cmd::kIdVersion;
  void encode(ByteWriter& w) const { w.put<std::uint8_t>(0); }
  static std::optional<VersionQuery> decode(std::span<const std::uint8_t> payload);
  bool operator==(const VersionQuery&) const = default;
};

//! Reply to VersionQuery.
struct VersionReply {
  static constexpr std::size_t kSerialSize = 11;  //!< 10 printable + NUL
  static constexpr std::size_t kNameSize = 32;
  std::uint16_t code = kVersionNotActivated;  //!< 0 activated, 0xFF01 not
  std::uint32_t version_crc = 0;              //!< firmware CRC (no zero bytes on the M100)
  std::string serial;                         //!< up to 10 characters
  std::string name;                           //!< up to 31 characters
  void encode(ByteWriter& w) const;
  static std::optional<VersionReply> decode(std::span<const std::uint8_t> payload);
  bool operator==(const VersionReply&) const = default;
};

//! Hardware and firmware read from a version name the way the 3.x SDK does.
struct HardwareVersion {
  std::string hardware;        //!< e.g. "M100"
  std::uint32_t firmware = 0;  //!< a.b.c.d as 0xAABBCCDD
  bool operator==(const HardwareVersion&) const = default;
};
//! Parses "SDK-v1.0 BETA M100-03.01.01.00": hardware before the '-', firmware
//! from the dotted numbers, with the M100's third field multiplied by ten as
//! the SDK does (so 03.01.01.00 reads 3.1.10.0). nullopt if malformed.
std::optional<HardwareVersion> parse_version_name(const std::string& name);
//! Packs a.b.c.d into 0xAABBCCDD.
constexpr std::uint32_t firmware_version(unsigned a, unsigned b, unsigned c, unsigned d) {
  return (a << 24) | (b << 16) | (c << 8) | d;
}

struct ActivateRequest {
  static constexpr std::uint8_t kSet = cmd::kSetActivation, kId = cmd::kIdActivate;
  std::uint32_t app_id = 0;                  //!< developer app id
  std::uint32_t api_level = 2;               //!< 2 on SDK 3.x
  std::uint32_t firmware_version = 0;        //!< echoed from the version reply (0x03010A00)
  std::array<std::uint8_t, 32> bundle_id{};  //!< app bundle id, zero padded
  void encode(ByteWriter& w) const;
  static std::optional<ActivateRequest> decode(std::span<const std::uint8_t> payload);
  bool operator==(const ActivateRequest&) const = default;
};

//! Broadcast frequency codes.
enum class FrequencyCode : std::uint8_t {
  off = 0,
  hz1 = 1,
  hz10 = 2,
  hz50 = 3,
  hz100 = 4,
  keep = 5
};
//! Rate of a code [Hz]; nullopt for keep or an unknown code.
std::optional<unsigned> frequency_hz(FrequencyCode code);

struct BroadcastFrequency {
  static constexpr std::uint8_t kSet = cmd::kSetActivation, kId = cmd::kIdFrequency;
  std::array<std::uint8_t, 16> codes{};  //!< one FrequencyCode per item (slots 0-11)
  void encode(ByteWriter& w) const { w.bytes(codes); }
  static std::optional<BroadcastFrequency> decode(std::span<const std::uint8_t> payload);
  bool operator==(const BroadcastFrequency&) const = default;
};

struct DataToMobile {
  static constexpr std::uint8_t kSet = cmd::kSetActivation, kId = cmd::kIdToMobile;
  static constexpr std::size_t kMaxSize = 100;
  std::array<std::uint8_t, kMaxSize> bytes{};  //!< data
  std::size_t size = 0;                        //!< bytes used
  void encode(ByteWriter& w) const { w.bytes({bytes.data(), size}); }
  static std::optional<DataToMobile> decode(std::span<const std::uint8_t> payload);
  bool operator==(const DataToMobile& o) const;
};

struct ControlAuthorityRequest {
  static constexpr std::uint8_t kSet = cmd::kSetControl, kId = cmd::kIdControlAuthority;
  bool obtain = true;  //!< true obtain, false release
  void encode(ByteWriter& w) const { w.put<std::uint8_t>(obtain ? 1 : 0); }
  static std::optional<ControlAuthorityRequest> decode(std::span<const std::uint8_t> payload);
  bool operator==(const ControlAuthorityRequest&) const = default;
};

enum class TaskCommand : std::uint8_t { go_home = 1, take_off = 4, land = 6 };

struct TaskRequest {
  static constexpr std::uint8_t kSet = cmd::kSetControl, kId = cmd::kIdTask;
  std::uint8_t task_seq = 1;                    //!< counts from 1
  TaskCommand command = TaskCommand::take_off;  //!< what to do
  void encode(ByteWriter& w) const;
  static std::optional<TaskRequest> decode(std::span<const std::uint8_t> payload);
  bool operator==(const TaskRequest&) const = default;
};

//! Horizontal input (mode bits 7:6).
enum class HorizontalMode : std::uint8_t { angle_deg = 0, velocity_m_s = 1, position_offset_m = 2 };
//! Vertical input (mode bits 5:4).
enum class VerticalMode : std::uint8_t { velocity_m_s = 0, height_m = 1, thrust_pct = 2 };
//! Yaw input (mode bit 3).
enum class YawMode : std::uint8_t { angle_deg = 0, rate_deg_s = 1 };
//! Frame of horizontal inputs (mode bits 2:1).
enum class HorizontalFrame : std::uint8_t { ground = 0, body = 1 };

//! The movement-control mode byte as typed fields.
struct MovementMode {
  HorizontalMode horizontal = HorizontalMode::angle_deg;  //!< bits 7:6
  VerticalMode vertical = VerticalMode::velocity_m_s;     //!< bits 5:4
  YawMode yaw = YawMode::rate_deg_s;                      //!< bit 3
  HorizontalFrame frame = HorizontalFrame::ground;        //!< bits 2:1
  bool stable = false;                                    //!< bit 0
  //! The wire byte.
  std::uint8_t to_byte() const;
  //! nullopt for the reserved value 11 in a two-bit field or frame value above 1.
  static std::optional<MovementMode> from_byte(std::uint8_t b);
  bool operator==(const MovementMode&) const = default;
};

struct MovementControl {
  static constexpr std::uint8_t kSet = cmd::kSetControl, kId = cmd::kIdMovement;
  MovementMode mode;  //!< how to read the four numbers
  float x = 0;        //!< roll [deg] / velocity x [m/s] / offset x [m]
  float y = 0;        //!< pitch [deg] / velocity y [m/s] / offset y [m]
  float z = 0;        //!< climb [m/s] / height [m] / thrust [%]
  float yaw = 0;      //!< yaw [deg, ground] or yaw rate [deg/s]
  void encode(ByteWriter& w) const;
  static std::optional<MovementControl> decode(std::span<const std::uint8_t> payload);
  bool operator==(const MovementControl&) const = default;
};

struct ArmRequest {
  static constexpr std::uint8_t kSet = cmd::kSetControl, kId = cmd::kIdArm;
  bool arm = true;  //!< true arm, false disarm
  void encode(ByteWriter& w) const { w.put<std::uint8_t>(arm ? 1 : 0); }
  static std::optional<ArmRequest> decode(std::span<const std::uint8_t> payload);
  bool operator==(const ArmRequest&) const = default;
};

struct VirtualRcSettings {
  static constexpr std::uint8_t kSet = cmd::kSetVirtualRc, kId = cmd::kIdVirtualRc;
  bool enable = false;          //!< bit 0
  bool fall_back_to_rc = true;  //!< bit 1
  void encode(ByteWriter& w) const;
  static std::optional<VirtualRcSettings> decode(std::span<const std::uint8_t> payload);
  bool operator==(const VirtualRcSettings&) const = default;
};

struct VirtualRcData {
  static constexpr std::uint8_t kSet = cmd::kSetVirtualRc, kId = cmd::kIdVirtualRc;
  std::array<std::uint32_t, 16> channels{};  //!< 1024 +- 660
  void encode(ByteWriter& w) const;
  static std::optional<VirtualRcData> decode(std::span<const std::uint8_t> payload);
  bool operator==(const VirtualRcData&) const = default;
};

// ---- pushes --------------------------------------------------------------------

//! Broadcast items, by bit of the flag.
enum class BroadcastItem : std::uint8_t {
  time = 0,
  quaternion,
  acceleration,
  velocity,
  angular_rate,
  position,
  magnetometer,
  rc,
  gimbal,
  flight_status,
  battery,
  control_device,
  count_
};
inline constexpr std::size_t kBroadcastItems = static_cast<std::size_t>(BroadcastItem::count_);
//! Bytes of each item on the wire.
inline constexpr std::array<std::size_t, kBroadcastItems> kBroadcastItemSize{9, 16, 12, 13, 12, 25,
                                                                             6, 12, 13, 1,  1,  2};
//! Flag bit of an item.
constexpr std::uint16_t item_bit(BroadcastItem i) {
  return static_cast<std::uint16_t>(1U << static_cast<unsigned>(i));
}
//! All twelve items.
inline constexpr std::uint16_t kAllBroadcastItems = 0x0FFF;

enum class FlightStatus : std::uint8_t {
  standby = 1,
  taking_off = 2,
  in_air = 3,
  landing = 4,
  finishing_landing = 5,
};

struct TimeStamp {
  std::uint32_t ticks = 0;     //!< time [1/400 s]
  std::uint32_t ns = 0;        //!< nanoseconds part
  std::uint8_t sync_flag = 0;  //!< hardware sync flag
  bool operator==(const TimeStamp&) const = default;
};
struct QuaternionF {
  float w = 1, x = 0, y = 0, z = 0;  //!< ground to body
  bool operator==(const QuaternionF&) const = default;
};
struct Vector3F {
  float x = 0, y = 0, z = 0;  //!< components
  bool operator==(const Vector3F&) const = default;
};
struct VelocityItem {
  Vector3F v_ground_m_s;       //!< velocity, ground frame [m/s]
  bool healthy = true;         //!< bit 0
  std::uint8_t sensor_id = 0;  //!< bits 1-4
  bool operator==(const VelocityItem&) const = default;
};
struct PositionItem {
  double latitude_rad = 0;      //!< WGS84
  double longitude_rad = 0;     //!< WGS84
  float altitude_m = 0;         //!< barometric/fused altitude
  float height_m = 0;           //!< above take-off
  std::uint8_t gps_health = 0;  //!< 0-5
  bool operator==(const PositionItem&) const = default;
};
struct MagnetometerItem {
  std::int16_t x = 0, y = 0, z = 0;  //!< raw
  bool operator==(const MagnetometerItem&) const = default;
};
//! RC stick values +-10000; mode P -8000, A 0, F 8000; gear up -10000, down -4545.
struct RcItem {
  std::int16_t roll = 0, pitch = 0, yaw = 0, throttle = 0, mode = 0, gear = 0;  //!< channels
  bool operator==(const RcItem&) const = default;
};
struct GimbalItem {
  float roll_deg = 0, pitch_deg = 0, yaw_deg = 0;  //!< angles [deg]
  std::uint8_t limit_bits = 0;                     //!< limit flags
  bool operator==(const GimbalItem&) const = default;
};
//! Who flies the aircraft.
struct ControlDeviceItem {
  std::uint8_t control_mode = 0;   //!< flight-controller control mode
  std::uint8_t device = 0;         //!< bits 0-2: 0 RC, 1 app, 2 onboard
  bool onboard_authority = false;  //!< bit 3
  bool virtual_rc = false;         //!< bit 4
  bool operator==(const ControlDeviceItem&) const = default;
};

//! The flight-data push; only the items whose flag bit is set are on the wire.
struct FlightData {
  static constexpr std::uint8_t kSet = cmd::kSetBroadcast, kId = cmd::kIdFlightData;
  std::uint16_t flag = 0;            //!< items present
  TimeStamp time;                    //!< bit 0
  QuaternionF q_ground_body;         //!< bit 1
  Vector3F acceleration;             //!< bit 2 (ground frame)
  VelocityItem velocity;             //!< bit 3
  Vector3F angular_rate_rad_s;       //!< bit 4 (body)
  PositionItem position;             //!< bit 5
  MagnetometerItem magnetometer;     //!< bit 6
  RcItem rc;                         //!< bit 7
  GimbalItem gimbal;                 //!< bit 8
  std::uint8_t flight_status = 1;    //!< bit 9 (FlightStatus)
  std::uint8_t battery_pct = 0;      //!< bit 10
  ControlDeviceItem control_device;  //!< bit 11
  //! True if item `i` is present.
  bool has(BroadcastItem i) const { return (flag & item_bit(i)) != 0; }
  void encode(ByteWriter& w) const;
  //! Rejects flags with bits 12-15 and any length that does not match the flag.
  static std::optional<FlightData> decode(std::span<const std::uint8_t> payload);
  //! Compares the flag and the present items only.
  bool same_items(const FlightData& o) const;
};
//! Payload bytes (after set/id) for a flag.
std::size_t flight_data_size(std::uint16_t flag);

struct LostAuthority {
  static constexpr std::uint8_t kSet = cmd::kSetBroadcast, kId = cmd::kIdLostAuthority;
  std::uint8_t reason = 0x04;  //!< 0x04 on the M100
  void encode(ByteWriter& w) const { w.put(reason); }
  static std::optional<LostAuthority> decode(std::span<const std::uint8_t> payload);
  bool operator==(const LostAuthority&) const = default;
};

// ---- helpers ---------------------------------------------------------------------

//! Any command or push, decoded.
using Message = std::variant<VersionQuery, ActivateRequest, BroadcastFrequency, DataToMobile,
                             ControlAuthorityRequest, TaskRequest, MovementControl, ArmRequest,
                             VirtualRcSettings, VirtualRcData, FlightData, LostAuthority>;

//! Decodes a non-ACK frame's data by set/id (and length for 05:00); nullopt
//! for an unknown command or a malformed payload.
std::optional<Message> decode_message(std::uint8_t set, std::uint8_t id,
                                      std::span<const std::uint8_t> payload);
//! Same, from a parsed frame (nullopt for ACK frames).
std::optional<Message> decode_message(const FrameView& frame);

//! Encodes a message's payload.
template <typename M>
Payload encode_payload(const M& m) {
  Payload p;
  ByteWriter w(p);
  m.encode(w);
  return p;
}

//! A command frame for message `m`.
template <typename M>
FrameBytes make_message(const FrameHeader& header, const M& m, const AesEcb* cipher = nullptr) {
  const Payload p = encode_payload(m);
  return make_command(header, M::kSet, M::kId, p.view(), cipher);
}

//! An ACK frame answering `request` (same session and SEQ) with `payload`.
FrameBytes make_ack(const FrameHeader& request, std::span<const std::uint8_t> payload,
                    const AesEcb* cipher = nullptr);
//! An ACK frame carrying a u16 code.
FrameBytes make_ack_code(const FrameHeader& request, std::uint16_t code,
                         const AesEcb* cipher = nullptr);

}  // namespace firmware_bridge::dji
