#include "autonomy/drivers/dji_driver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "firmware_bridge/dji/timing.hpp"

namespace autonomy::drivers {

namespace dji = firmware_bridge::dji;
using std::chrono::nanoseconds;

namespace {

constexpr std::uint8_t kFirstAckSession = 2;  // sessions 2-31 want an ACK
constexpr std::size_t kReadChunk = 512;
constexpr int kMaxReadsPerPoll = 64;  // bounds the work of one poll()
constexpr int kMaxWriteAttempts = 20;

nanoseconds to_ns(double s) {
  return nanoseconds(static_cast<std::int64_t>(std::llround(s * 1e9)));
}

std::string ms(double s) {
  return std::to_string(static_cast<int>(std::lround(s * 1000.0))) + " ms";
}

const char* activation_text(std::uint16_t code) {
  switch (code) {
    case 1:
      return "parameter error";
    case 2:
      return "encode error (wrong app key?)";
    case 3:
      return "new device: activate once through DJI GO";
    case 4:
      return "DJI GO not connected";
    case 5:
      return "DJI GO has no internet";
    case 6:
      return "server refused the app id or key";
    case 7:
      return "access level error";
    case 8:
      return "SDK version error";
    default:
      return "unknown code";
  }
}

const char* authority_text(std::uint16_t code) {
  switch (code & 0xFFU) {  // the SDK reads control-set codes by their low byte
    case 0x00:
      return "RC mode switch not in F";
    case 0x01:
      return "released";
    case 0x02:
      return "obtained";
    case 0x03:
      return "obtain in progress";
    case 0x04:
      return "release in progress";
    case 0x06:
      return "RC needs F mode";
    default:
      return "unknown code";
  }
}

const char* arm_text(std::uint16_t code) {
  switch (code & 0xFFU) {
    case 0:
      return "ok";
    case 1:
      return "needs control authority";
    case 2:
      return "already in that state";
    case 3:
      return "aircraft in the air";
    default:
      return "unknown code";
  }
}

DjiResult failure(DjiError e, std::string message, std::uint16_t code = 0) {
  return DjiResult{e, code, std::move(message)};
}

// Copies the items present in `in` over `out`.
void merge(const dji::FlightData& in, dji::FlightData& out) {
  using I = dji::BroadcastItem;
  if (in.has(I::time)) out.time = in.time;
  if (in.has(I::quaternion)) out.q_ground_body = in.q_ground_body;
  if (in.has(I::acceleration)) out.acceleration = in.acceleration;
  if (in.has(I::velocity)) out.velocity = in.velocity;
  if (in.has(I::angular_rate)) out.angular_rate_rad_s = in.angular_rate_rad_s;
  if (in.has(I::position)) out.position = in.position;
  if (in.has(I::magnetometer)) out.magnetometer = in.magnetometer;
  if (in.has(I::rc)) out.rc = in.rc;
  if (in.has(I::gimbal)) out.gimbal = in.gimbal;
  if (in.has(I::flight_status)) out.flight_status = in.flight_status;
  if (in.has(I::battery)) out.battery_pct = in.battery_pct;
  if (in.has(I::control_device)) out.control_device = in.control_device;
  out.flag |= in.flag;
}

}  // namespace

const char* to_string(DjiError e) {
  switch (e) {
    case DjiError::none:
      return "none";
    case DjiError::timeout:
      return "timeout";
    case DjiError::refused:
      return "refused";
    case DjiError::disconnected:
      return "disconnected";
    case DjiError::write_failed:
      return "write failed";
    case DjiError::no_session:
      return "no free session";
    case DjiError::bad_reply:
      return "bad reply";
    case DjiError::not_activated:
      return "not activated";
  }
  return "unknown";
}

DjiDriver::DjiDriver(DjiPort& port, DjiDriverConfig config)
    : port_(port), config_(std::move(config)) {
  if (config_.encrypt) {
    const auto key = dji::parse_app_key(config_.app_key_hex);
    if (!key) throw std::invalid_argument("DjiDriver: app key must be 64 hex digits");
    cipher_.emplace(*key);
  }
  next_movement_ = port_.now();
}

// ---- link ----------------------------------------------------------------------------

dji::Encryption DjiDriver::request_encryption() const {
  return activated_ && cipher_ ? dji::Encryption::aes : dji::Encryption::none;
}

const dji::AesEcb* DjiDriver::request_cipher() const {
  return activated_ && cipher_ ? &*cipher_ : nullptr;
}

void DjiDriver::hang_up() {
  if (!connected_) return;
  connected_ = false;
  activated_ = false;
  authority_ = false;
  movement_.reset();
  parser_.set_cipher(nullptr);
  parser_.discard_buffer();
  for (auto& p : pending_) p.active = false;
  ++counters_.hangups;
}

bool DjiDriver::write_frame(const dji::FrameBytes& frame) {
  if (!connected_ || frame.size == 0) return false;
  std::span<const std::uint8_t> rest = frame.view();
  for (int attempt = 0; attempt < kMaxWriteAttempts && !rest.empty(); ++attempt) {
    const PortIo io = port_.write(rest);
    if (io.status == PortStatus::hung_up) {
      hang_up();
      return false;
    }
    if (io.status == PortStatus::error) return false;
    rest = rest.subspan(std::min(io.bytes, rest.size()));
    if (!rest.empty()) port_.wait(nanoseconds(1'000'000));
  }
  return rest.empty();
}

void DjiDriver::poll() {
  if (!connected_) return;
  std::array<std::uint8_t, kReadChunk> buf;
  for (int i = 0; i < kMaxReadsPerPoll; ++i) {
    const PortIo io = port_.read(buf);
    if (io.status == PortStatus::hung_up || io.status == PortStatus::error) {
      hang_up();
      return;
    }
    if (io.status == PortStatus::would_block || io.bytes == 0) break;
    parser_.feed(std::span<const std::uint8_t>(buf.data(), io.bytes),
                 [this](const dji::FrameView& f) { handle(f); });
  }
  if (movement_ && authority_) {
    const nanoseconds now = port_.now();
    if (now >= next_movement_) {
      send_movement(*movement_);
      const nanoseconds period = to_ns(config_.control_period_s);
      next_movement_ += period;
      if (next_movement_ <= now) next_movement_ = now + period;  // fell behind: do not burst
    }
  }
}

void DjiDriver::spin_for(nanoseconds duration) {
  const nanoseconds end = port_.now() + duration;
  for (;;) {
    poll();
    const nanoseconds now = port_.now();
    if (now >= end) return;
    nanoseconds wait = end - now;
    if (movement_ && authority_)
      wait = std::min(wait, std::max(nanoseconds(0), next_movement_ - now));
    port_.wait(std::max(wait, nanoseconds(100'000)));
  }
}

DjiResult DjiDriver::ensure_connected() {
  if (connected_) return {};
  const nanoseconds now = port_.now();
  if (reopen_attempted_ && now - last_reopen_attempt_ < to_ns(config_.reconnect_interval_s)) {
    return failure(DjiError::disconnected, "flight controller: reconnecting (next try within " +
                                               ms(config_.reconnect_interval_s) + ")");
  }
  reopen_attempted_ = true;
  last_reopen_attempt_ = now;
  if (!port_.reopen()) return failure(DjiError::disconnected, "flight controller: reopen failed");
  connected_ = true;
  parser_.discard_buffer();
  DjiResult r = handshake();
  if (r) ++counters_.reconnects;
  return r;
}

bool DjiDriver::broadcast_stale() const {
  return !latest_ || port_.now() - latest_->received > to_ns(config_.broadcast_timeout_s);
}

// ---- frames in ---------------------------------------------------------------------

void DjiDriver::handle(const dji::FrameView& frame) {
  if (frame.header.is_ack) {
    Pending& p = pending_[frame.header.session];
    if (p.active && !p.done && p.seq == frame.header.seq) {
      p.reply.assign(frame.data.begin(), frame.data.end());
      p.done = true;
    } else {
      ++counters_.stray_acks;  // e.g. a late ACK after its request timed out
    }
    return;
  }
  if (frame.cmd_set() == dji::cmd::kSetBroadcast && frame.cmd_id() == dji::cmd::kIdFlightData) {
    handle_broadcast(frame.payload());
  } else if (frame.cmd_set() == dji::cmd::kSetBroadcast &&
             frame.cmd_id() == dji::cmd::kIdLostAuthority) {
    ++counters_.lost_authority;
    authority_ = false;
    authority_lost_ = true;
    movement_.reset();
    if (on_lost_authority_) on_lost_authority_();
  } else {
    ++counters_.unknown_frames;
  }
}

void DjiDriver::handle_broadcast(std::span<const std::uint8_t> payload) {
  const auto fd = dji::FlightData::decode(payload);
  if (!fd) {
    ++counters_.bad_broadcasts;
    return;
  }
  ++counters_.broadcasts;
  DjiBroadcast b;
  b.data = *fd;
  b.received = port_.now();
  if (fd->has(dji::BroadcastItem::time)) {
    b.fc_time_s = dji::seconds(fd->time);
  } else if (latest_) {
    b.fc_time_s = latest_->fc_time_s;
  }
  if (!latest_) latest_ = DjiBroadcast{};
  merge(*fd, latest_->data);
  latest_->fc_time_s = b.fc_time_s;
  latest_->received = b.received;
  if (on_broadcast_) on_broadcast_(b);
}

// ---- requests ------------------------------------------------------------------------

DjiResult DjiDriver::request(const char* what, std::uint8_t set, std::uint8_t id,
                             std::span<const std::uint8_t> payload, double timeout_s,
                             std::vector<std::uint8_t>& reply) {
  if (!connected_)
    return failure(DjiError::disconnected, std::string(what) + ": port not connected");
  std::uint8_t session = 0;
  for (std::uint8_t s = kFirstAckSession; s <= dji::kMaxSession; ++s) {
    if (!pending_[s].active) {
      session = s;
      break;
    }
  }
  if (session == 0) return failure(DjiError::no_session, std::string(what) + ": all sessions busy");
  const std::uint16_t seq = seq_++;
  Pending& p = pending_[session];
  p = Pending{true, false, seq, {}};
  const auto frame = dji::make_command(dji::FrameHeader{session, false, request_encryption(), seq},
                                       set, id, payload, request_cipher());
  if (!write_frame(frame)) {
    p.active = false;
    return failure(connected_ ? DjiError::write_failed : DjiError::disconnected,
                   std::string(what) + ": could not write the request");
  }
  const nanoseconds deadline = port_.now() + to_ns(timeout_s);
  for (;;) {
    poll();
    if (!connected_) {
      return failure(DjiError::disconnected, std::string(what) + ": port hung up while waiting");
    }
    if (p.done) {
      p.active = false;
      ++counters_.acks;
      reply = std::move(p.reply);
      return {};
    }
    const nanoseconds now = port_.now();
    if (now >= deadline) {
      p.active = false;
      ++counters_.timeouts;
      return failure(DjiError::timeout, std::string(what) + ": no ACK within " + ms(timeout_s) +
                                            " (session " + std::to_string(session) + ", seq " +
                                            std::to_string(seq) + ")");
    }
    nanoseconds wait = deadline - now;
    if (movement_ && authority_)
      wait = std::min(wait, std::max(nanoseconds(0), next_movement_ - now));
    port_.wait(std::max(wait, nanoseconds(50'000)));
  }
}

DjiResult DjiDriver::code_request(const char* what, std::uint8_t set, std::uint8_t id,
                                  std::span<const std::uint8_t> payload, double timeout_s,
                                  std::uint16_t success_code) {
  std::vector<std::uint8_t> reply;
  DjiResult r = request(what, set, id, payload, timeout_s, reply);
  if (!r) return r;
  const auto code = dji::AckCode::decode(reply);
  if (!code) return failure(DjiError::bad_reply, std::string(what) + ": ACK shorter than 2 bytes");
  r.code = code->code;
  // Control-set codes are compared by their low byte, as the SDK does.
  const bool ok = set == dji::cmd::kSetControl ? (code->code & 0xFFU) == success_code
                                               : code->code == success_code;
  if (!ok) {
    r.error = DjiError::refused;
    r.message = std::string(what) + ": refused with code " + std::to_string(code->code);
  }
  return r;
}

DjiResult DjiDriver::query_version(DjiVersionInfo* info) {
  std::vector<std::uint8_t> reply;
  const auto p = dji::encode_payload(dji::VersionQuery{});
  DjiResult r = request("version query", dji::VersionQuery::kSet, dji::VersionQuery::kId, p.view(),
                        config_.ack_timeout_s, reply);
  if (!r) return r;
  const auto v = dji::VersionReply::decode(reply);
  const auto hw = v ? dji::parse_version_name(v->name) : std::nullopt;
  if (!v || !hw) {
    return failure(DjiError::bad_reply,
                   "version query: malformed reply (" + std::to_string(reply.size()) + " bytes)");
  }
  DjiVersionInfo out{v->code == dji::kVersionActivated,
                     v->version_crc,
                     v->serial,
                     v->name,
                     hw->hardware,
                     hw->firmware};
  r.code = v->code;
  version_ = out;
  if (info) *info = out;
  return r;
}

DjiResult DjiDriver::activate() {
  if (!version_) {
    return failure(DjiError::not_activated, "activation: needs a version reply first");
  }
  dji::ActivateRequest a;
  a.app_id = config_.app_id;
  a.api_level = config_.api_level;
  a.firmware_version = version_->firmware;
  // Without a bundle id the SDK sends 32 ASCII '0' (its placeholder for iOS verification).
  const std::string bundle = config_.bundle_id.empty() ? std::string(32, '0') : config_.bundle_id;
  std::copy_n(bundle.begin(), std::min(bundle.size(), a.bundle_id.size()), a.bundle_id.begin());
  const auto p = dji::encode_payload(a);
  DjiResult r =
      code_request("activation", a.kSet, a.kId, p.view(), config_.activation_timeout_s, 0);
  if (r.error == DjiError::refused) {
    r.message = "activation: " + std::string(activation_text(r.code)) + " (code " +
                std::to_string(r.code) + ")";
  }
  if (!r) return r;
  activated_ = true;
  if (cipher_) parser_.set_cipher(&*cipher_);  // the SDK installs the key after a good ACK
  return r;
}

DjiResult DjiDriver::set_broadcast_frequency(const std::array<std::uint8_t, 16>& codes) {
  const auto p = dji::encode_payload(dji::BroadcastFrequency{codes});
  return code_request("broadcast frequency", dji::BroadcastFrequency::kSet,
                      dji::BroadcastFrequency::kId, p.view(), config_.ack_timeout_s, 0);
}

DjiResult DjiDriver::handshake() {
  if (DjiResult r = query_version(); !r) return r;
  if (DjiResult r = activate(); !r) return r;
  return set_broadcast_frequency(config_.frequency_codes);
}

DjiResult DjiDriver::obtain_control() {
  if (!activated_) return failure(DjiError::not_activated, "obtain control: not activated");
  const auto p = dji::encode_payload(dji::ControlAuthorityRequest{true});
  DjiResult r = code_request("obtain control", dji::ControlAuthorityRequest::kSet,
                             dji::ControlAuthorityRequest::kId, p.view(), config_.ack_timeout_s,
                             static_cast<std::uint16_t>(dji::ControlAuthorityAck::obtained));
  if (r.error == DjiError::refused) {
    r.message = "obtain control: " + std::string(authority_text(r.code));
  }
  if (!r) return r;
  authority_ = true;
  authority_lost_ = false;
  next_movement_ = port_.now();
  return r;
}

DjiResult DjiDriver::release_control() {
  if (!activated_) return failure(DjiError::not_activated, "release control: not activated");
  const auto p = dji::encode_payload(dji::ControlAuthorityRequest{false});
  movement_.reset();
  DjiResult r = code_request("release control", dji::ControlAuthorityRequest::kSet,
                             dji::ControlAuthorityRequest::kId, p.view(), config_.ack_timeout_s,
                             static_cast<std::uint16_t>(dji::ControlAuthorityAck::released));
  if (r) authority_ = false;
  return r;
}

DjiResult DjiDriver::arm(bool on) {
  const char* what = on ? "arm" : "disarm";
  if (!activated_) return failure(DjiError::not_activated, std::string(what) + ": not activated");
  const auto p = dji::encode_payload(dji::ArmRequest{on});
  DjiResult r = code_request(what, dji::ArmRequest::kSet, dji::ArmRequest::kId, p.view(),
                             config_.ack_timeout_s, 0);
  if (r.error == DjiError::refused) r.message = std::string(what) + ": " + arm_text(r.code);
  return r;
}

DjiResult DjiDriver::task(const char* what, dji::TaskCommand command) {
  if (!activated_) return failure(DjiError::not_activated, std::string(what) + ": not activated");
  task_seq_ = task_seq_ == 0xFF ? 1 : static_cast<std::uint8_t>(task_seq_ + 1);  // from 1, never 0
  const auto p = dji::encode_payload(dji::TaskRequest{task_seq_, command});
  DjiResult r =
      code_request(what, dji::TaskRequest::kSet, dji::TaskRequest::kId, p.view(),
                   config_.ack_timeout_s, static_cast<std::uint16_t>(dji::TaskAck::started));
  if (r.error == DjiError::refused)
    r.message = std::string(what) + ": task refused by the aircraft";
  return r;
}

DjiResult DjiDriver::take_off() {
  return task("take off", dji::TaskCommand::take_off);
}
DjiResult DjiDriver::land() {
  return task("land", dji::TaskCommand::land);
}
DjiResult DjiDriver::go_home() {
  return task("go home", dji::TaskCommand::go_home);
}

// ---- movement ---------------------------------------------------------------------------

void DjiDriver::set_movement(const dji::MovementControl& command) {
  if (!movement_) next_movement_ = port_.now();
  movement_ = command;
}

void DjiDriver::stop_movement() {
  movement_.reset();
}

bool DjiDriver::send_movement(const dji::MovementControl& command) {
  const auto frame = dji::make_message(dji::FrameHeader{0, false, request_encryption(), seq_++},
                                       command, request_cipher());
  if (!write_frame(frame)) return false;
  ++counters_.movement_sent;
  return true;
}

}  // namespace autonomy::drivers
