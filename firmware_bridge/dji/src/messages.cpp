#include "firmware_bridge/dji/messages.hpp"

#include <algorithm>
#include <cstdio>

#include "firmware_bridge/dji/parser.hpp"

namespace firmware_bridge::dji {
namespace {

// Decodes with `body` when the payload is exactly `size` bytes long.
template <typename M, typename Body>
std::optional<M> exact(std::span<const std::uint8_t> payload, std::size_t size, Body body) {
  if (payload.size() != size) return std::nullopt;
  ByteReader r(payload);
  M m{};
  if (!body(r, m) || r.short_read()) return std::nullopt;
  return m;
}

void put_text(ByteWriter& w, const std::string& s, std::size_t field) {
  std::array<std::uint8_t, 64> buf{};
  std::copy_n(s.begin(), std::min(s.size(), field - 1), buf.begin());
  w.bytes({buf.data(), field});
}

std::string get_text(ByteReader& r, std::size_t field) {
  std::array<std::uint8_t, 64> buf{};
  r.bytes({buf.data(), field});
  const auto end =
      std::find(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(field), std::uint8_t{0});
  return std::string(buf.begin(), end);
}

void put_v3(ByteWriter& w, const Vector3F& v) {
  w.put(v.x);
  w.put(v.y);
  w.put(v.z);
}
Vector3F get_v3(ByteReader& r) {
  Vector3F v;
  v.x = r.get<float>();
  v.y = r.get<float>();
  v.z = r.get<float>();
  return v;
}

}  // namespace

std::optional<AckCode> AckCode::decode(std::span<const std::uint8_t> payload) {
  if (payload.size() < 2) return std::nullopt;
  ByteReader r(payload);
  return AckCode{r.get<std::uint16_t>()};
}

std::optional<VersionQuery> VersionQuery::decode(std::span<const std::uint8_t> payload) {
  return exact<VersionQuery>(
      payload, 1, [](ByteReader& r, VersionQuery&) { return r.get<std::uint8_t>() == 0; });
}

void VersionReply::encode(ByteWriter& w) const {
  w.put(code);
  w.put(version_crc);
  put_text(w, serial, kSerialSize);
  put_text(w, name, kNameSize);
}

std::optional<VersionReply> VersionReply::decode(std::span<const std::uint8_t> payload) {
  return exact<VersionReply>(payload, 2 + 4 + kSerialSize + kNameSize,
                             [](ByteReader& r, VersionReply& m) {
                               m.code = r.get<std::uint16_t>();
                               m.version_crc = r.get<std::uint32_t>();
                               m.serial = get_text(r, kSerialSize);
                               m.name = get_text(r, kNameSize);
                               return true;
                             });
}

std::optional<HardwareVersion> parse_version_name(const std::string& name) {
  // "SDK-v1.0 BETA M100-03.01.01.00": the last word is HARDWARE-AA.BB.CC.DD.
  const auto space = name.rfind(' ');
  const std::string word = space == std::string::npos ? name : name.substr(space + 1);
  const auto dash = word.find('-');
  if (dash == std::string::npos || dash == 0) return std::nullopt;
  unsigned a = 0, b = 0, c = 0, d = 0;
  char tail = 0;
  if (std::sscanf(word.c_str() + dash + 1, "%u.%u.%u.%u%c", &a, &b, &c, &d, &tail) != 4 ||
      a > 255 || b > 255 || c > 255 || d > 255) {
    return std::nullopt;
  }
  HardwareVersion v{word.substr(0, dash), 0};
  // The M100 reports its third field divided by ten (03.01.01.00 is 3.1.10.0);
  // the SDK multiplies it back, and so do we.
  if (v.hardware == "M100") c *= 10;
  if (c > 255) return std::nullopt;
  v.firmware = firmware_version(a, b, c, d);
  return v;
}

void ActivateRequest::encode(ByteWriter& w) const {
  w.put(app_id);
  w.put(api_level);
  w.put(firmware_version);
  w.bytes(bundle_id);
}

std::optional<ActivateRequest> ActivateRequest::decode(std::span<const std::uint8_t> payload) {
  return exact<ActivateRequest>(payload, 44, [](ByteReader& r, ActivateRequest& m) {
    m.app_id = r.get<std::uint32_t>();
    m.api_level = r.get<std::uint32_t>();
    m.firmware_version = r.get<std::uint32_t>();
    r.bytes(m.bundle_id);
    return true;
  });
}

std::optional<unsigned> frequency_hz(FrequencyCode code) {
  switch (code) {
    case FrequencyCode::off:
      return 0U;
    case FrequencyCode::hz1:
      return 1U;
    case FrequencyCode::hz10:
      return 10U;
    case FrequencyCode::hz50:
      return 50U;
    case FrequencyCode::hz100:
      return 100U;
    case FrequencyCode::keep:
      break;
  }
  return std::nullopt;
}

std::optional<BroadcastFrequency> BroadcastFrequency::decode(
    std::span<const std::uint8_t> payload) {
  return exact<BroadcastFrequency>(payload, 16, [](ByteReader& r, BroadcastFrequency& m) {
    r.bytes(m.codes);
    return true;
  });
}

std::optional<DataToMobile> DataToMobile::decode(std::span<const std::uint8_t> payload) {
  if (payload.size() > kMaxSize) return std::nullopt;
  DataToMobile m;
  std::copy(payload.begin(), payload.end(), m.bytes.begin());
  m.size = payload.size();
  return m;
}

bool DataToMobile::operator==(const DataToMobile& o) const {
  return size == o.size && std::equal(bytes.begin(), bytes.begin() + size, o.bytes.begin());
}

std::optional<ControlAuthorityRequest> ControlAuthorityRequest::decode(
    std::span<const std::uint8_t> payload) {
  return exact<ControlAuthorityRequest>(payload, 1, [](ByteReader& r, ControlAuthorityRequest& m) {
    const auto v = r.get<std::uint8_t>();
    m.obtain = v == 1;
    return v <= 1;
  });
}

void TaskRequest::encode(ByteWriter& w) const {
  w.put(task_seq);
  w.put(static_cast<std::uint8_t>(command));
}

std::optional<TaskRequest> TaskRequest::decode(std::span<const std::uint8_t> payload) {
  return exact<TaskRequest>(payload, 2, [](ByteReader& r, TaskRequest& m) {
    m.task_seq = r.get<std::uint8_t>();
    const auto c = r.get<std::uint8_t>();
    m.command = static_cast<TaskCommand>(c);
    return c == 1 || c == 4 || c == 6;
  });
}

std::uint8_t MovementMode::to_byte() const {
  return static_cast<std::uint8_t>(
      (static_cast<unsigned>(horizontal) << 6) | (static_cast<unsigned>(vertical) << 4) |
      (static_cast<unsigned>(yaw) << 3) | (static_cast<unsigned>(frame) << 1) | (stable ? 1U : 0U));
}

std::optional<MovementMode> MovementMode::from_byte(std::uint8_t b) {
  const unsigned h = b >> 6, v = (b >> 4) & 3U, f = (b >> 1) & 3U;
  if (h > 2 || v > 2 || f > 1) return std::nullopt;
  MovementMode m;
  m.horizontal = static_cast<HorizontalMode>(h);
  m.vertical = static_cast<VerticalMode>(v);
  m.yaw = static_cast<YawMode>((b >> 3) & 1U);
  m.frame = static_cast<HorizontalFrame>(f);
  m.stable = (b & 1U) != 0;
  return m;
}

void MovementControl::encode(ByteWriter& w) const {
  w.put(mode.to_byte());
  w.put(x);
  w.put(y);
  w.put(z);
  w.put(yaw);
}

std::optional<MovementControl> MovementControl::decode(std::span<const std::uint8_t> payload) {
  return exact<MovementControl>(payload, 17, [](ByteReader& r, MovementControl& m) {
    const auto parsed_mode = MovementMode::from_byte(r.get<std::uint8_t>());
    m.x = r.get<float>();
    m.y = r.get<float>();
    m.z = r.get<float>();
    m.yaw = r.get<float>();
    if (!parsed_mode) return false;
    m.mode = *parsed_mode;
    return true;
  });
}

std::optional<ArmRequest> ArmRequest::decode(std::span<const std::uint8_t> payload) {
  return exact<ArmRequest>(payload, 1, [](ByteReader& r, ArmRequest& m) {
    const auto v = r.get<std::uint8_t>();
    m.arm = v == 1;
    return v <= 1;
  });
}

void VirtualRcSettings::encode(ByteWriter& w) const {
  w.put(static_cast<std::uint8_t>((enable ? 1U : 0U) | (fall_back_to_rc ? 2U : 0U)));
}

std::optional<VirtualRcSettings> VirtualRcSettings::decode(std::span<const std::uint8_t> payload) {
  return exact<VirtualRcSettings>(payload, 1, [](ByteReader& r, VirtualRcSettings& m) {
    const auto v = r.get<std::uint8_t>();
    m.enable = (v & 1U) != 0;
    m.fall_back_to_rc = (v & 2U) != 0;
    return v <= 3;
  });
}

void VirtualRcData::encode(ByteWriter& w) const {
  for (const auto c : channels) w.put(c);
}

std::optional<VirtualRcData> VirtualRcData::decode(std::span<const std::uint8_t> payload) {
  return exact<VirtualRcData>(payload, 64, [](ByteReader& r, VirtualRcData& m) {
    for (auto& c : m.channels) c = r.get<std::uint32_t>();
    return true;
  });
}

std::size_t flight_data_size(std::uint16_t flag) {
  std::size_t n = 2;
  for (std::size_t i = 0; i < kBroadcastItems; ++i) {
    if (flag & (1U << i)) n += kBroadcastItemSize[i];
  }
  return n;
}

void FlightData::encode(ByteWriter& w) const {
  w.put(flag);
  if (has(BroadcastItem::time)) {
    w.put(time.ticks);
    w.put(time.ns);
    w.put(time.sync_flag);
  }
  if (has(BroadcastItem::quaternion)) {
    w.put(q_ground_body.w);
    w.put(q_ground_body.x);
    w.put(q_ground_body.y);
    w.put(q_ground_body.z);
  }
  if (has(BroadcastItem::acceleration)) put_v3(w, acceleration);
  if (has(BroadcastItem::velocity)) {
    put_v3(w, velocity.v_ground_m_s);
    w.put(static_cast<std::uint8_t>((velocity.healthy ? 1U : 0U) |
                                    ((velocity.sensor_id & 0x0FU) << 1)));
  }
  if (has(BroadcastItem::angular_rate)) put_v3(w, angular_rate_rad_s);
  if (has(BroadcastItem::position)) {
    w.put(position.latitude_rad);
    w.put(position.longitude_rad);
    w.put(position.altitude_m);
    w.put(position.height_m);
    w.put(position.gps_health);
  }
  if (has(BroadcastItem::magnetometer)) {
    w.put(magnetometer.x);
    w.put(magnetometer.y);
    w.put(magnetometer.z);
  }
  if (has(BroadcastItem::rc)) {
    for (const auto v : {rc.roll, rc.pitch, rc.yaw, rc.throttle, rc.mode, rc.gear}) w.put(v);
  }
  if (has(BroadcastItem::gimbal)) {
    w.put(gimbal.roll_deg);
    w.put(gimbal.pitch_deg);
    w.put(gimbal.yaw_deg);
    w.put(gimbal.limit_bits);
  }
  if (has(BroadcastItem::flight_status)) w.put(flight_status);
  if (has(BroadcastItem::battery)) w.put(battery_pct);
  if (has(BroadcastItem::control_device)) {
    w.put(control_device.control_mode);
    w.put(static_cast<std::uint8_t>((control_device.device & 0x07U) |
                                    (control_device.onboard_authority ? 0x08U : 0U) |
                                    (control_device.virtual_rc ? 0x10U : 0U)));
  }
}

std::optional<FlightData> FlightData::decode(std::span<const std::uint8_t> payload) {
  if (payload.size() < 2) return std::nullopt;
  const auto flag = static_cast<std::uint16_t>(payload[0] | (payload[1] << 8));
  if ((flag & ~kAllBroadcastItems) != 0) return std::nullopt;
  return exact<FlightData>(payload, flight_data_size(flag), [](ByteReader& r, FlightData& m) {
    m.flag = r.get<std::uint16_t>();
    if (m.has(BroadcastItem::time)) {
      m.time.ticks = r.get<std::uint32_t>();
      m.time.ns = r.get<std::uint32_t>();
      m.time.sync_flag = r.get<std::uint8_t>();
    }
    if (m.has(BroadcastItem::quaternion)) {
      m.q_ground_body.w = r.get<float>();
      m.q_ground_body.x = r.get<float>();
      m.q_ground_body.y = r.get<float>();
      m.q_ground_body.z = r.get<float>();
    }
    if (m.has(BroadcastItem::acceleration)) m.acceleration = get_v3(r);
    if (m.has(BroadcastItem::velocity)) {
      m.velocity.v_ground_m_s = get_v3(r);
      const auto b = r.get<std::uint8_t>();
      m.velocity.healthy = (b & 1U) != 0;
      m.velocity.sensor_id = (b >> 1) & 0x0FU;
    }
    if (m.has(BroadcastItem::angular_rate)) m.angular_rate_rad_s = get_v3(r);
    if (m.has(BroadcastItem::position)) {
      m.position.latitude_rad = r.get<double>();
      m.position.longitude_rad = r.get<double>();
      m.position.altitude_m = r.get<float>();
      m.position.height_m = r.get<float>();
      m.position.gps_health = r.get<std::uint8_t>();
    }
    if (m.has(BroadcastItem::magnetometer)) {
      m.magnetometer.x = r.get<std::int16_t>();
      m.magnetometer.y = r.get<std::int16_t>();
      m.magnetometer.z = r.get<std::int16_t>();
    }
    if (m.has(BroadcastItem::rc)) {
      for (auto* v : {&m.rc.roll, &m.rc.pitch, &m.rc.yaw, &m.rc.throttle, &m.rc.mode, &m.rc.gear}) {
        *v = r.get<std::int16_t>();
      }
    }
    if (m.has(BroadcastItem::gimbal)) {
      m.gimbal.roll_deg = r.get<float>();
      m.gimbal.pitch_deg = r.get<float>();
      m.gimbal.yaw_deg = r.get<float>();
      m.gimbal.limit_bits = r.get<std::uint8_t>();
    }
    if (m.has(BroadcastItem::flight_status)) m.flight_status = r.get<std::uint8_t>();
    if (m.has(BroadcastItem::battery)) m.battery_pct = r.get<std::uint8_t>();
    if (m.has(BroadcastItem::control_device)) {
      m.control_device.control_mode = r.get<std::uint8_t>();
      const auto b = r.get<std::uint8_t>();
      m.control_device.device = b & 0x07U;
      m.control_device.onboard_authority = (b & 0x08U) != 0;
      m.control_device.virtual_rc = (b & 0x10U) != 0;
    }
    return true;
  });
}

bool FlightData::same_items(const FlightData& o) const {
  if (flag != o.flag) return false;
  using I = BroadcastItem;
  return (!has(I::time) || time == o.time) &&
         (!has(I::quaternion) || q_ground_body == o.q_ground_body) &&
         (!has(I::acceleration) || acceleration == o.acceleration) &&
         (!has(I::velocity) || velocity == o.velocity) &&
         (!has(I::angular_rate) || angular_rate_rad_s == o.angular_rate_rad_s) &&
         (!has(I::position) || position == o.position) &&
         (!has(I::magnetometer) || magnetometer == o.magnetometer) && (!has(I::rc) || rc == o.rc) &&
         (!has(I::gimbal) || gimbal == o.gimbal) &&
         (!has(I::flight_status) || flight_status == o.flight_status) &&
         (!has(I::battery) || battery_pct == o.battery_pct) &&
         (!has(I::control_device) || control_device == o.control_device);
}

std::optional<LostAuthority> LostAuthority::decode(std::span<const std::uint8_t> payload) {
  return exact<LostAuthority>(payload, 1, [](ByteReader& r, LostAuthority& m) {
    m.reason = r.get<std::uint8_t>();
    return true;
  });
}

namespace {
template <typename M>
std::optional<Message> as_message(std::span<const std::uint8_t> payload) {
  auto m = M::decode(payload);
  if (!m) return std::nullopt;
  return Message{std::move(*m)};
}
}  // namespace

std::optional<Message> decode_message(std::uint8_t set, std::uint8_t id,
                                      std::span<const std::uint8_t> payload) {
  switch ((set << 8) | id) {
    case (cmd::kSetActivation << 8) | cmd::kIdVersion:
      return as_message<VersionQuery>(payload);
    case (cmd::kSetActivation << 8) | cmd::kIdActivate:
      return as_message<ActivateRequest>(payload);
    case (cmd::kSetActivation << 8) | cmd::kIdFrequency:
      return as_message<BroadcastFrequency>(payload);
    case (cmd::kSetActivation << 8) | cmd::kIdToMobile:
      return as_message<DataToMobile>(payload);
    case (cmd::kSetControl << 8) | cmd::kIdControlAuthority:
      return as_message<ControlAuthorityRequest>(payload);
    case (cmd::kSetControl << 8) | cmd::kIdTask:
      return as_message<TaskRequest>(payload);
    case (cmd::kSetControl << 8) | cmd::kIdMovement:
      return as_message<MovementControl>(payload);
    case (cmd::kSetControl << 8) | cmd::kIdArm:
      return as_message<ArmRequest>(payload);
    case (cmd::kSetBroadcast << 8) | cmd::kIdFlightData:
      return as_message<FlightData>(payload);
    case (cmd::kSetBroadcast << 8) | cmd::kIdLostAuthority:
      return as_message<LostAuthority>(payload);
    case (cmd::kSetVirtualRc << 8) | cmd::kIdVirtualRc:
      // SDK 3.3+ sends settings and data under one id; the length tells them apart.
      return payload.size() == 1 ? as_message<VirtualRcSettings>(payload)
                                 : as_message<VirtualRcData>(payload);
    case (cmd::kSetVirtualRc << 8) | cmd::kIdVirtualRcData:
      // DJI's Virtual RC Protocol page and SDK <= 3.1 put channel data at 05:01.
      return as_message<VirtualRcData>(payload);
    default:
      return std::nullopt;
  }
}

std::optional<Message> decode_message(const FrameView& frame) {
  if (frame.header.is_ack || frame.data.size() < 2) return std::nullopt;
  return decode_message(frame.cmd_set(), frame.cmd_id(), frame.payload());
}

FrameBytes make_ack(const FrameHeader& request, std::span<const std::uint8_t> payload,
                    const AesEcb* cipher) {
  FrameHeader h = request;
  h.is_ack = true;
  if (cipher == nullptr) h.encryption = Encryption::none;
  return make_frame(h, payload, cipher);
}

FrameBytes make_ack_code(const FrameHeader& request, std::uint16_t code, const AesEcb* cipher) {
  const std::array<std::uint8_t, 2> p{static_cast<std::uint8_t>(code & 0xFFU),
                                      static_cast<std::uint8_t>(code >> 8)};
  return make_ack(request, p, cipher);
}

}  // namespace firmware_bridge::dji
