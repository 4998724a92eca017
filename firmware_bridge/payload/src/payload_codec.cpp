#include "firmware_bridge/payload/payload_codec.hpp"

#include "firmware_bridge/bytes/little_endian.hpp"

namespace firmware_bridge::payload {

namespace {
constexpr std::uint8_t kRodBit = 0x01;
constexpr std::uint8_t kMagnetBit = 0x02;
constexpr std::uint8_t kFreshBit = 0x04;
constexpr std::uint8_t kTimeoutBit = 0x08;
constexpr std::uint8_t kReservedBits = 0xF0;

void put16(std::array<std::uint8_t, 8>& d, std::size_t off, std::uint16_t v) {
  bytes::store_le(d.data() + off, v);
}
std::uint16_t get16(const std::array<std::uint8_t, 8>& d, std::size_t off) {
  return bytes::load_le<std::uint16_t>(d.data() + off);
}
}  // namespace

PayloadFrame encode_status(const PayloadIds& ids, const Status& s) {
  PayloadFrame f{ids.status(), 8, {}};
  f.data[0] = s.sequence;
  f.data[1] = static_cast<std::uint8_t>(
      (s.rod_switch_closed ? kRodBit : 0) | (s.magnet_on ? kMagnetBit : 0) |
      (s.lidar_fresh ? kFreshBit : 0) | (s.command_timeout ? kTimeoutBit : 0));
  put16(f.data, 2, s.lidar_distance_cm);
  f.data[4] = static_cast<std::uint8_t>(s.lidar_status);
  f.data[5] = s.last_command_sequence;
  put16(f.data, 6, s.node_time_ms);
  return f;
}

PayloadFrame encode_heartbeat(const PayloadIds& ids, const Heartbeat& h) {
  PayloadFrame f{ids.heartbeat(), 8, {}};
  bytes::store_le(f.data.data(), h.uptime_ms);
  f.data[4] = static_cast<std::uint8_t>(h.state);
  f.data[5] = h.version;
  put16(f.data, 6, h.rx_errors);
  return f;
}

PayloadFrame encode_magnet_command(const PayloadIds& ids, const MagnetCommand& c) {
  PayloadFrame f{ids.magnet_command(), 2, {}};
  f.data[0] = c.sequence;
  f.data[1] = c.on ? 1 : 0;
  return f;
}

std::variant<Message, DecodeError> decode(const PayloadIds& ids, const PayloadFrame& f) {
  const auto& d = f.data;
  if (f.id == ids.status()) {
    if (f.dlc != 8) return DecodeError::kBadDlc;
    if ((d[1] & kReservedBits) != 0 || d[4] > 3) return DecodeError::kBadValue;
    Status s;
    s.sequence = d[0];
    s.rod_switch_closed = (d[1] & kRodBit) != 0;
    s.magnet_on = (d[1] & kMagnetBit) != 0;
    s.lidar_fresh = (d[1] & kFreshBit) != 0;
    s.command_timeout = (d[1] & kTimeoutBit) != 0;
    s.lidar_distance_cm = get16(d, 2);
    s.lidar_status = static_cast<LidarStatus>(d[4]);
    s.last_command_sequence = d[5];
    s.node_time_ms = get16(d, 6);
    return Message{s};
  }
  if (f.id == ids.heartbeat()) {
    if (f.dlc != 8) return DecodeError::kBadDlc;
    if (d[4] > 2) return DecodeError::kBadValue;
    Heartbeat h;
    h.uptime_ms = bytes::load_le<std::uint32_t>(d.data());
    h.state = static_cast<NodeState>(d[4]);
    h.version = d[5];
    h.rx_errors = get16(d, 6);
    return Message{h};
  }
  if (f.id == ids.magnet_command()) {
    if (f.dlc != 2) return DecodeError::kBadDlc;
    if (d[1] > 1) return DecodeError::kBadValue;
    return Message{MagnetCommand{d[0], d[1] == 1}};
  }
  return DecodeError::kUnknownId;
}

std::optional<Message> Decoder::push(const PayloadFrame& f) {
  auto r = decode(ids_, f);
  if (auto* e = std::get_if<DecodeError>(&r)) {
    switch (*e) {
      case DecodeError::kUnknownId:
        ++counters_.unknown_id;
        break;
      case DecodeError::kBadDlc:
        ++counters_.bad_dlc;
        break;
      case DecodeError::kBadValue:
        ++counters_.bad_value;
        break;
    }
    return std::nullopt;
  }
  Message m = std::get<Message>(r);
  auto gap = [](std::optional<std::uint8_t>& last, std::uint8_t seq) -> std::uint64_t {
    const std::uint64_t g = last ? static_cast<std::uint8_t>(seq - *last - 1) : 0;
    last = seq;
    return g;
  };
  if (const auto* s = std::get_if<Status>(&m)) {
    ++counters_.status;
    counters_.lost_status += gap(last_status_seq_, s->sequence);
  } else if (const auto* c = std::get_if<MagnetCommand>(&m)) {
    ++counters_.commands;
    counters_.lost_commands += gap(last_command_seq_, c->sequence);
  } else {
    ++counters_.heartbeats;
  }
  return m;
}

}  // namespace firmware_bridge::payload
