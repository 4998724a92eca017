#include "rig/devices/flight_controller_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "firmware_bridge/dji/timing.hpp"

namespace rig::devices {

namespace dji = firmware_bridge::dji;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::int64_t kNsPerS = 1'000'000'000;
// Broadcast schedule: one slot per period of the fastest item rate
// (firmware_bridge/dji/timing.hpp).
constexpr std::int64_t kBroadcastPeriodNs = kNsPerS / dji::kMaxBroadcastHz;
// RC channel values on the wire.
constexpr std::int16_t kRcModeP = -8000, kRcModeA = 0, kRcModeF = 8000;
constexpr std::int16_t kGearUp = -10000, kGearDown = -4545;
constexpr double kRcFullScale = 10000.0;
// Control-device codes (item 11, bits 0-2).
constexpr std::uint8_t kDeviceRc = 0, kDeviceOnboard = 2;

std::int64_t to_ns(double s) {
  return static_cast<std::int64_t>(std::llround(s * 1e9));
}

double clamp_sym(double v, double limit, bool& clamped) {
  const double c = std::clamp(v, -limit, limit);
  clamped |= c != v;
  return c;
}

double clamp_range(double v, double lo, double hi, bool& clamped) {
  const double c = std::clamp(v, lo, hi);
  clamped |= c != v;
  return c;
}

std::int16_t rc_channel(double normalised) {
  return static_cast<std::int16_t>(std::lround(std::clamp(normalised, -1.0, 1.0) * kRcFullScale));
}

}  // namespace

FlightControllerEmulator::FlightControllerEmulator(FlightControllerParams params,
                                                   FlightControllerScenario scenario,
                                                   FlightControllerVehicle& vehicle,
                                                   std::int64_t t0_ns)
    : params_(std::move(params)),
      scenario_(std::move(scenario)),
      vehicle_(vehicle),
      parser_(params_.max_frame_size),
      activated_(scenario_.already_activated),
      status_since_ns_(t0_ns),
      rates_hz_(params_.default_rates_hz),
      t0_ns_(t0_ns),
      now_ns_(t0_ns) {
  if (!scenario_.app_key_hex.empty()) {
    const auto key = dji::parse_app_key(scenario_.app_key_hex);
    if (!key) throw std::invalid_argument("flight controller: app key must be 64 hex digits");
    cipher_.emplace(*key);
  }
  if (activated_ && cipher_) parser_.set_cipher(&*cipher_);
}

// ---- wire in -------------------------------------------------------------------

void FlightControllerEmulator::receive(std::span<const std::uint8_t> bytes, std::int64_t t_ns) {
  now_ns_ = std::max(now_ns_, t_ns);
  parser_.feed(bytes, [&](const dji::FrameView& f) { handle(f, t_ns); });
}

void FlightControllerEmulator::handle(const dji::FrameView& frame, std::int64_t t_ns) {
  if (frame.header.is_ack) {
    ++counters_.unexpected_acks;
    return;
  }
  const auto message = dji::decode_message(frame);
  if (!message) {
    if (frame.header.encryption == dji::Encryption::aes) {
      // Decrypted with our key into nonsense: the sender's key is not the one
      // registered for this app. The N1 answers that with "encode error".
      // The answer goes in plaintext: the sender could not read our cipher.
      ++counters_.undecodable_encrypted;
      dji::FrameHeader plain = frame.header;
      plain.encryption = dji::Encryption::none;
      reply_code(plain, static_cast<std::uint16_t>(dji::ActivationResult::encode_error), t_ns);
    } else {
      ++counters_.unknown_commands;
    }
    return;
  }
  ++counters_.requests;
  // The SDK may resend a request with the same session and SEQ: answer it
  // again without running it twice.
  const auto& cached = acks_[frame.header.session];
  if (frame.header.session >= 2 && cached.valid && cached.seq == frame.header.seq) {
    ++counters_.acks_resent;
    enqueue(t_ns + to_ns(params_.reply_latency_s), cached.bytes);
    return;
  }
  dispatch(*message, frame.header, t_ns);
}

void FlightControllerEmulator::dispatch(const dji::Message& m, const dji::FrameHeader& h,
                                        std::int64_t t_ns) {
  const bool control_set = std::holds_alternative<dji::ControlAuthorityRequest>(m) ||
                           std::holds_alternative<dji::TaskRequest>(m) ||
                           std::holds_alternative<dji::MovementControl>(m) ||
                           std::holds_alternative<dji::ArmRequest>(m) ||
                           std::holds_alternative<dji::VirtualRcSettings>(m) ||
                           std::holds_alternative<dji::VirtualRcData>(m);
  if (control_set && !activated_) {
    ++counters_.not_activated;  // the N1 ignores an unactivated SDK
    return;
  }
  if (std::holds_alternative<dji::VersionQuery>(m)) {
    const dji::VersionReply r{activated_ ? dji::kVersionActivated : dji::kVersionNotActivated,
                              params_.version_crc, params_.serial_number, params_.version_name};
    reply(h, dji::encode_payload(r).view(), t_ns);
  } else if (const auto* a = std::get_if<dji::ActivateRequest>(&m)) {
    reply_code(h, on_activate(*a), t_ns);
  } else if (const auto* f = std::get_if<dji::BroadcastFrequency>(&m)) {
    reply_code(h, on_frequency(*f), t_ns);
  } else if (const auto* c = std::get_if<dji::ControlAuthorityRequest>(&m)) {
    reply_code(h, on_authority(*c), t_ns);
  } else if (const auto* t = std::get_if<dji::TaskRequest>(&m)) {
    reply_code(h, on_task(*t), t_ns);
  } else if (const auto* arm = std::get_if<dji::ArmRequest>(&m)) {
    reply_code(h, on_arm(*arm), t_ns);
  } else if (const auto* mc = std::get_if<dji::MovementControl>(&m)) {
    on_movement(*mc, t_ns);
  } else if (const auto* vs = std::get_if<dji::VirtualRcSettings>(&m)) {
    ++counters_.virtual_rc;
    virtual_rc_enabled_ = vs->enable && authority_;
  } else if (std::holds_alternative<dji::VirtualRcData>(m)) {
    ++counters_.virtual_rc;
  } else if (std::holds_alternative<dji::DataToMobile>(m)) {
    ++counters_.data_to_mobile;
  } else {
    ++counters_.unknown_commands;  // pushes are aircraft -> computer only
  }
}

// ---- commands -------------------------------------------------------------------

std::uint16_t FlightControllerEmulator::on_activate(const dji::ActivateRequest& r) {
  using R = dji::ActivationResult;
  R result = R::success;
  if (scenario_.forced_activation_result) {
    result = *scenario_.forced_activation_result;
  } else if (r.api_level != params_.api_level) {
    result = R::sdk_version_error;
  } else if (r.firmware_version != params_.firmware_version) {
    result = R::parameter_error;
  } else if (r.app_id != scenario_.app_id) {
    result = R::server_refused;  // the DJI server does not know this app
  }
  if (result == R::success) {
    activated_ = true;
    if (cipher_) parser_.set_cipher(&*cipher_);
  }
  return static_cast<std::uint16_t>(result);
}

std::uint16_t FlightControllerEmulator::on_frequency(const dji::BroadcastFrequency& f) {
  for (std::size_t i = 0; i < dji::kBroadcastItems; ++i) {
    if (f.codes[i] > static_cast<std::uint8_t>(dji::FrequencyCode::keep)) {
      return static_cast<std::uint16_t>(dji::FrequencyAck::parameter_error);
    }
  }
  for (std::size_t i = 0; i < dji::kBroadcastItems; ++i) {
    if (const auto hz = dji::frequency_hz(static_cast<dji::FrequencyCode>(f.codes[i]))) {
      rates_hz_[i] = *hz;
    }
  }
  return static_cast<std::uint16_t>(dji::FrequencyAck::ok);
}

std::uint16_t FlightControllerEmulator::on_authority(const dji::ControlAuthorityRequest& r) {
  using A = dji::ControlAuthorityAck;
  if (!r.obtain) {
    if (authority_) vehicle_.brake_and_hover();
    authority_ = false;
    virtual_rc_enabled_ = false;
    return static_cast<std::uint16_t>(A::released);
  }
  if (vehicle_.state().rc.mode != RcMode::f) return static_cast<std::uint16_t>(A::rc_not_in_f_mode);
  if (compass_failsafe_) {
    ++counters_.refused_in_failsafe;
    return static_cast<std::uint16_t>(A::needs_f_mode);  // the N1 flies ATTI, not GPS mode
  }
  authority_ = true;
  last_movement_ns_.reset();
  return static_cast<std::uint16_t>(A::obtained);
}

bool FlightControllerEmulator::airborne_status() const {
  return status_ != dji::FlightStatus::standby;
}

std::uint16_t FlightControllerEmulator::on_arm(const dji::ArmRequest& r) {
  using A = dji::ArmAck;
  if (!authority_) return static_cast<std::uint16_t>(A::needs_control);
  // "In air" is the N1's own flight status: it has no foot switches to consult.
  if (airborne_status()) return static_cast<std::uint16_t>(A::in_air);
  const auto s = vehicle_.state();
  if (s.motors_on == r.arm) return static_cast<std::uint16_t>(A::already_in_state);
  vehicle_.set_motors(r.arm);
  return static_cast<std::uint16_t>(A::ok);
}

std::uint16_t FlightControllerEmulator::on_task(const dji::TaskRequest& r) {
  const auto failed = static_cast<std::uint16_t>(dji::TaskAck::failed);
  const auto started = static_cast<std::uint16_t>(dji::TaskAck::started);
  if (!authority_) return failed;
  const auto s = vehicle_.state();
  switch (r.command) {
    case dji::TaskCommand::take_off:
      if (status_ != dji::FlightStatus::standby || !s.on_ground) return failed;
      vehicle_.start_task(FcTask::take_off);
      status_ = dji::FlightStatus::taking_off;
      break;
    case dji::TaskCommand::land:
      if (status_ != dji::FlightStatus::in_air) return failed;
      vehicle_.start_task(FcTask::land);
      status_ = dji::FlightStatus::landing;
      break;
    case dji::TaskCommand::go_home:
      if (status_ != dji::FlightStatus::in_air || s.gps_health < params_.go_home_min_gps_health) {
        return failed;
      }
      vehicle_.start_task(FcTask::go_home);
      break;
  }
  status_since_ns_ = now_ns_;
  last_movement_ns_.reset();  // a task is not movement control: no brake timeout
  return started;
}

void FlightControllerEmulator::on_movement(const dji::MovementControl& m, std::int64_t t_ns) {
  if (!authority_ || !std::isfinite(m.x) || !std::isfinite(m.y) || !std::isfinite(m.z) ||
      !std::isfinite(m.yaw)) {
    ++counters_.movement_ignored;
    return;
  }
  FcSetpoint sp;
  bool clamped = false;
  const Eigen::Vector2d xy(m.x, m.y);
  switch (m.mode.horizontal) {
    case dji::HorizontalMode::angle_deg:
      sp.horizontal = FcSetpoint::Horizontal::tilt;
      sp.xy = {clamp_sym(xy.x() * kDeg, params_.max_tilt_rad, clamped),
               clamp_sym(xy.y() * kDeg, params_.max_tilt_rad, clamped)};
      break;
    case dji::HorizontalMode::velocity_m_s:
      sp.horizontal = FcSetpoint::Horizontal::velocity;
      sp.xy = {clamp_sym(xy.x(), params_.max_horizontal_velocity_m_s, clamped),
               clamp_sym(xy.y(), params_.max_horizontal_velocity_m_s, clamped)};
      break;
    case dji::HorizontalMode::position_offset_m:
      sp.horizontal = FcSetpoint::Horizontal::position_offset;
      sp.xy = {clamp_sym(xy.x(), params_.max_position_offset_m, clamped),
               clamp_sym(xy.y(), params_.max_position_offset_m, clamped)};
      break;
  }
  sp.frame = m.mode.frame == dji::HorizontalFrame::body ? FcSetpoint::Frame::body
                                                        : FcSetpoint::Frame::ground;
  switch (m.mode.vertical) {
    case dji::VerticalMode::velocity_m_s:
      sp.vertical = FcSetpoint::Vertical::velocity;
      sp.z = clamp_sym(m.z, params_.max_vertical_velocity_m_s, clamped);
      break;
    case dji::VerticalMode::height_m:
      sp.vertical = FcSetpoint::Vertical::height;
      sp.z = clamp_range(m.z, 0.0, params_.max_height_m, clamped);
      break;
    case dji::VerticalMode::thrust_pct:
      sp.vertical = FcSetpoint::Vertical::thrust;
      sp.z = clamp_range(m.z, 0.0, 100.0, clamped) / 100.0;
      break;
  }
  if (m.mode.yaw == dji::YawMode::rate_deg_s) {
    sp.yaw_mode = FcSetpoint::Yaw::rate;
    sp.yaw = clamp_sym(m.yaw * kDeg, params_.max_yaw_rate_rad_s, clamped);
  } else {
    sp.yaw_mode = FcSetpoint::Yaw::angle;
    sp.yaw = std::remainder(m.yaw * kDeg, 2.0 * std::numbers::pi);
  }
  sp.stable = m.mode.stable;
  vehicle_.set_setpoint(sp);
  last_mode_byte_ = m.mode.to_byte();
  last_movement_ns_ = t_ns;
  braked_after_timeout_ = false;
  ++counters_.movement_accepted;
  if (clamped) ++counters_.movement_clamped;
  if (observer_.movement) observer_.movement(m, clamped, t_ns);
}

// ---- wire out ---------------------------------------------------------------------

void FlightControllerEmulator::enqueue(std::int64_t t_ns, std::span<const std::uint8_t> bytes) {
  TimedBytes tb{t_ns, {bytes.begin(), bytes.end()}};
  const auto at = std::upper_bound(out_.begin(), out_.end(), t_ns,
                                   [](std::int64_t t, const TimedBytes& b) { return t < b.t_ns; });
  out_.insert(at, std::move(tb));
}

void FlightControllerEmulator::reply(const dji::FrameHeader& request,
                                     std::span<const std::uint8_t> payload, std::int64_t t_ns) {
  if (request.session == 0) return;  // session 0 wants no ACK
  // Mirror the request's encryption once a key is installed.
  const dji::AesEcb* cipher =
      request.encryption == dji::Encryption::aes && activated_ && cipher_ ? &*cipher_ : nullptr;
  const auto frame = dji::make_ack(request, payload, cipher);
  if (frame.size == 0) return;
  auto& cache = acks_[request.session];
  cache.valid = true;
  cache.seq = request.seq;
  cache.bytes.assign(frame.view().begin(), frame.view().end());
  ++counters_.acks_sent;
  enqueue(t_ns + to_ns(params_.reply_latency_s), frame.view());
}

void FlightControllerEmulator::reply_code(const dji::FrameHeader& request, std::uint16_t code,
                                          std::int64_t t_ns) {
  const std::array<std::uint8_t, 2> p{static_cast<std::uint8_t>(code & 0xFFU),
                                      static_cast<std::uint8_t>(code >> 8)};
  reply(request, p, t_ns);
}

std::size_t FlightControllerEmulator::pop_due(std::int64_t t_ns, std::vector<TimedBytes>& out) {
  std::size_t n = 0;
  while (!out_.empty() && out_.front().t_ns <= t_ns) {
    out.push_back(std::move(out_.front()));
    out_.pop_front();
    ++n;
  }
  return n;
}

std::optional<std::int64_t> FlightControllerEmulator::next_output_ns() const {
  if (out_.empty()) return std::nullopt;
  return out_.front().t_ns;
}

// ---- time ----------------------------------------------------------------------------

void FlightControllerEmulator::step(std::int64_t t_ns) {
  now_ns_ = std::max(now_ns_, t_ns);
  const FcVehicleState s = vehicle_.state();
  update_compass(s, now_ns_);
  update_authority(s, now_ns_);
  update_status(s, now_ns_);
  update_movement_timeout(now_ns_);
  run_broadcasts(s, now_ns_);
}

// Debounced both ways: single noisy samples neither engage nor end the failsafe.
void FlightControllerEmulator::update_compass(const FcVehicleState& s, std::int64_t t_ns) {
  if (s.magnetometer_disturbed != compass_disturbed_) {
    compass_disturbed_ = s.magnetometer_disturbed;
    compass_state_since_ns_ = t_ns;
  }
  const std::int64_t held_ns = t_ns - compass_state_since_ns_;
  if (compass_disturbed_ && !compass_failsafe_ &&
      held_ns >= to_ns(params_.compass_failsafe_debounce_s)) {
    set_compass_failsafe(true);
  } else if (!compass_disturbed_ && compass_failsafe_ &&
             held_ns >= to_ns(params_.compass_recovery_s)) {
    set_compass_failsafe(false);
  }
}

void FlightControllerEmulator::set_compass_failsafe(bool on) {
  if (on && !compass_failsafe_) ++counters_.compass_failsafes;
  compass_failsafe_ = on;
  failsafe_handled_ = false;
}

void FlightControllerEmulator::update_authority(const FcVehicleState& s, std::int64_t t_ns) {
  if (compass_failsafe_ && !failsafe_handled_) {
    failsafe_handled_ = true;
    if (authority_) revoke_authority(t_ns);
    if (airborne_status() || !s.on_ground) {
      // ATTI: level attitude, hold height and heading, no position hold.
      FcSetpoint atti;
      atti.horizontal = FcSetpoint::Horizontal::tilt;
      atti.vertical = FcSetpoint::Vertical::velocity;
      atti.yaw_mode = FcSetpoint::Yaw::rate;
      vehicle_.set_setpoint(atti);
    }
    return;
  }
  if (!compass_failsafe_ && !failsafe_handled_) {
    failsafe_handled_ = true;  // back in GPS mode: hold position until commanded
    if (airborne_status() || !s.on_ground) vehicle_.brake_and_hover();
  }
  if (!authority_ || s.rc.mode == RcMode::f) return;
  // The pilot moved the switch out of F: the RC takes over at once.
  revoke_authority(t_ns);
  vehicle_.brake_and_hover();
}

void FlightControllerEmulator::revoke_authority(std::int64_t t_ns) {
  authority_ = false;
  virtual_rc_enabled_ = false;
  const auto push = dji::make_message(dji::FrameHeader{0, false, dji::Encryption::none, next_seq()},
                                      dji::LostAuthority{});
  ++counters_.lost_authority_pushes;
  enqueue(t_ns, push.view());
}

void FlightControllerEmulator::update_status(const FcVehicleState& s, std::int64_t t_ns) {
  using F = dji::FlightStatus;
  const F before = status_;
  switch (status_) {
    case F::standby:
      // A take-off under movement control, judged as the N1 judges it: its own height
      // has risen. With the motors off, leaving the ground is the airframe settling or
      // being carried; a MAV tipping on its pads (a dead rotor) has not lifted off.
      if (!s.on_ground && s.motors_on && s.height_above_takeoff_m > params_.liftoff_height_m)
        status_ = F::in_air;
      break;
    case F::taking_off:
      if (!s.on_ground &&
          (s.height_above_takeoff_m >= params_.takeoff_complete_height_m || s.takeoff_task_done)) {
        status_ = F::in_air;
      } else if (s.on_ground && t_ns - status_since_ns_ >= to_ns(params_.takeoff_timeout_s)) {
        status_ = F::standby;
      }
      break;
    case F::in_air:
    case F::landing:
      if (s.on_ground) status_ = F::finishing_landing;
      break;
    case F::finishing_landing:
      if (!s.on_ground) {
        status_ = F::in_air;
      } else if (t_ns - status_since_ns_ >= to_ns(params_.finishing_landing_s)) {
        vehicle_.set_motors(false);
        status_ = F::standby;
      }
      break;
  }
  if (status_ != before) status_since_ns_ = t_ns;
}

void FlightControllerEmulator::update_movement_timeout(std::int64_t t_ns) {
  if (!authority_ || !last_movement_ns_ || braked_after_timeout_) return;
  if (t_ns - *last_movement_ns_ < to_ns(params_.movement_timeout_s)) return;
  braked_after_timeout_ = true;
  ++counters_.movement_timeouts;
  vehicle_.brake_and_hover();
}

void FlightControllerEmulator::run_broadcasts(const FcVehicleState& s, std::int64_t t_ns) {
  for (;;) {
    const std::int64_t tick_ns =
        t0_ns_ + static_cast<std::int64_t>(tick_index_) * kBroadcastPeriodNs;
    if (tick_ns > t_ns) return;
    std::uint16_t flag = 0;
    for (std::size_t i = 0; i < dji::kBroadcastItems; ++i) {
      const unsigned hz = rates_hz_[i];
      if (hz != 0 && tick_index_ % (dji::kMaxBroadcastHz / hz) == 0)
        flag |= static_cast<std::uint16_t>(1U << i);
    }
    ++tick_index_;
    if (flag == 0) continue;
    const auto fd = make_broadcast(s, tick_ns, flag);
    const auto frame =
        dji::make_message(dji::FrameHeader{0, false, dji::Encryption::none, next_seq()}, fd);
    ++counters_.broadcasts_sent;
    enqueue(tick_ns, frame.view());
    if (observer_.broadcast) observer_.broadcast(fd, tick_ns);
  }
}

dji::FlightData FlightControllerEmulator::make_broadcast(const FcVehicleState& s,
                                                         std::int64_t tick_ns,
                                                         std::uint16_t flag) const {
  dji::FlightData fd;
  fd.flag = flag;
  const std::int64_t since_ns = tick_ns - t0_ns_;
  fd.time.ticks = static_cast<std::uint32_t>(since_ns / dji::kNsPerTick);
  fd.time.ns = static_cast<std::uint32_t>(since_ns % dji::kNsPerTick);
  const auto& q = s.q_ground_body;
  fd.q_ground_body = {static_cast<float>(q.w()), static_cast<float>(q.x()),
                      static_cast<float>(q.y()), static_cast<float>(q.z())};
  // Velocity and acceleration on the wire: ground frame north, east, up.
  fd.acceleration = {static_cast<float>(s.a_ground_m_s2.x()),
                     static_cast<float>(s.a_ground_m_s2.y()),
                     static_cast<float>(-s.a_ground_m_s2.z())};
  fd.velocity.v_ground_m_s = {static_cast<float>(s.v_ground_m_s.x()),
                              static_cast<float>(s.v_ground_m_s.y()),
                              static_cast<float>(-s.v_ground_m_s.z())};
  fd.velocity.healthy = s.gps_health > 0;
  fd.velocity.sensor_id = 0;
  fd.angular_rate_rad_s = {static_cast<float>(s.w_body_rad_s.x()),
                           static_cast<float>(s.w_body_rad_s.y()),
                           static_cast<float>(s.w_body_rad_s.z())};
  fd.position = {s.latitude_rad, s.longitude_rad, static_cast<float>(s.altitude_m),
                 static_cast<float>(s.height_above_takeoff_m), s.gps_health};
  const std::int16_t mode = s.rc.mode == RcMode::p   ? kRcModeP
                            : s.rc.mode == RcMode::a ? kRcModeA
                                                     : kRcModeF;
  fd.rc = {rc_channel(s.rc.roll),
           rc_channel(s.rc.pitch),
           rc_channel(s.rc.yaw),
           rc_channel(s.rc.throttle),
           mode,
           s.rc.gear_up ? kGearUp : kGearDown};
  auto counts = [&](double gauss) {
    const double c = std::round(gauss * params_.magnetometer_counts_per_gauss);
    if (!std::isfinite(c)) return std::int16_t{0};
    return static_cast<std::int16_t>(std::clamp(c, -32768.0, 32767.0));
  };
  fd.magnetometer = {counts(s.magnetometer_body_gauss.x()), counts(s.magnetometer_body_gauss.y()),
                     counts(s.magnetometer_body_gauss.z())};
  fd.flight_status = static_cast<std::uint8_t>(status_);
  fd.battery_pct = static_cast<std::uint8_t>(std::lround(std::clamp(s.battery_pct, 0.0, 100.0)));
  fd.control_device.control_mode = authority_ ? last_mode_byte_ : 0;
  fd.control_device.device = authority_ ? kDeviceOnboard : kDeviceRc;
  fd.control_device.onboard_authority = authority_;
  fd.control_device.virtual_rc = virtual_rc_enabled_;
  return fd;
}

}  // namespace rig::devices
