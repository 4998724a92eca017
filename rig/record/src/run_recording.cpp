#include "rig/record/run_recording.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/record/run_recording_schemas.hpp"

namespace rig::record {

namespace dji = firmware_bridge::dji;
namespace telemetry = firmware_bridge::telemetry;
namespace transport = firmware_bridge::transport;
using firmware_bridge::params::ParameterNode;

RunRecordingOptions load_run_recording_options(const std::filesystem::path& models_dir) {
  const auto root = ParameterNode::load_file(models_dir / "record" / "recorder.yaml");
  RunRecordingOptions o;
  o.recorder = load_recorder_options(root.child("recorder"));
  const auto run = root.child("run_recording");
  auto period_ns = [](double hz) { return static_cast<std::uint64_t>(std::llround(1e9 / hz)); };
  o.truth_period_ns = period_ns(run.number("truth_rate_hz", 1.0, 1000.0));
  o.counters_period_ns = period_ns(run.number("counters_rate_hz", 0.01, 100.0));
  o.downlink_hold_ns =
      static_cast<std::uint64_t>(std::llround(run.number("downlink_hold_s", 0.0, 1.0) * 1e9));
  const auto fox = root.child("foxglove");
  auto ns = [](double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); };
  o.foxglove.path_sample_period_ns = ns(fox.number("path_sample_period_s", 0.02, 60.0));
  o.foxglove.path_publish_period_ns = ns(fox.number("path_publish_period_s", 0.02, 600.0));
  o.foxglove.path_max_poses = static_cast<std::size_t>(fox.integer("path_max_poses", 2, 100000));
  o.foxglove.camera_scale = fox.number("camera_scale", 0.01, 1.0);
  o.foxglove.jpeg_quality = static_cast<int>(fox.integer("jpeg_quality", 1, 100));
  return o;
}

RunRecording::RunRecording(const std::filesystem::path& file, const RunRecordingOptions& options,
                           const std::vector<std::string>& mavs, bool landing_platform,
                           std::vector<MavView> views)
    : file_(file), options_(options), recorder_(file, options.recorder) {
  topics_.emplace_back();  // channel ids count from 1
  auto add = [&](const std::string& topic, std::string_view name, std::string_view schema) {
    topics_.push_back(topic);
    return recorder_.add_channel(topic, name, schema);
  };
  for (const auto& id : mavs) mavs_.push_back({.id = id});
  // Grouped by kind, each group in scenario order: ids are stable for a scenario.
  for (auto& m : mavs_) m.truth = add("/truth/" + m.id, schemas::kMavTruth, schemas::mav_truth());
  if (landing_platform) {
    platform_ = add("/truth/landing_platform", schemas::kPlatformTruth, schemas::platform_truth());
  }
  for (auto& m : mavs_) {
    m.broadcast = add("/fc/" + m.id + "/broadcast", schemas::kFcBroadcast, schemas::fc_broadcast());
  }
  for (auto& m : mavs_) {
    m.movement = add("/fc/" + m.id + "/movement", schemas::kFcMovement, schemas::fc_movement());
  }
  for (auto& m : mavs_) {
    m.fc_counters =
        add("/devices/" + m.id + "/fc", schemas::kDeviceCounters, schemas::device_counters());
    m.feet_counters =
        add("/devices/" + m.id + "/feet", schemas::kDeviceCounters, schemas::device_counters());
  }
  for (auto& m : mavs_) {
    m.downlink = add("/mission/" + m.id + "/downlink", schemas::kDownlink, schemas::downlink());
  }
  for (auto& m : mavs_) {
    m.events =
        add("/mission/" + m.id + "/events", schemas::kMissionEvent, schemas::mission_event());
  }
  faults_ = add("/faults", schemas::kFaultEvent, schemas::fault_event());
  // After /faults, so the channel ids of a run without a picking MAV stay as they were.
  for (std::size_t i = 0; i < mavs_.size() && i < views.size(); ++i) {
    if (views[i].payload)
      mavs_[i].payload =
          add("/payload/" + mavs_[i].id, schemas::kPayloadTruth, schemas::payload_truth());
  }
  views.resize(mavs.size());
  for (std::size_t i = 0; i < mavs.size(); ++i) views[i].id = mavs[i];
  foxglove_ = std::make_unique<FoxgloveView>(recorder_, topics_, std::move(views), landing_platform,
                                             options.foxglove);
}

RunRecording::~RunRecording() = default;

RunRecording::Mav* RunRecording::find(std::string_view mav) {
  for (auto& m : mavs_) {
    if (m.id == mav) return &m;
  }
  return nullptr;
}

bool RunRecording::due(std::int64_t t_ns, std::uint64_t period_ns, std::uint64_t& due_ns) {
  const auto t = static_cast<std::uint64_t>(std::max<std::int64_t>(t_ns, 0));
  if (t < due_ns) return false;
  due_ns = (t / period_ns + 1) * period_ns;  // the next multiple of the period
  return true;
}

void RunRecording::write(ChannelId channel, std::uint64_t t_ns) {
  recorder_.write(channel, t_ns, t_ns, json_.str());
}

void RunRecording::mav_truth(std::int64_t t_ns, std::string_view mav,
                             const vehicle::Matrice100& body) {
  Mav* m = find(mav);
  if (finished_ || !m || !due(t_ns, options_.truth_period_ns, m->truth_due_ns)) return;
  const auto s = body.state();
  const Eigen::Vector3d x_axis = s.q_world_body * Eigen::Vector3d::UnitX();
  const auto& a = body.acceleration_world_m_s2();
  std::uint64_t switches = 0;
  for (std::size_t i = 0; i < body.foot_switches().size(); ++i) {
    if (body.foot_switches()[i]) switches |= 1U << i;
  }
  json_.clear();
  json_.begin_object()
      .xyz("p_world_m", s.p_world_m.x(), s.p_world_m.y(), s.p_world_m.z())
      .xyz("v_world_m_s", s.v_world_m_s.x(), s.v_world_m_s.y(), s.v_world_m_s.z())
      .key("q_world_body")
      .begin_object()
      .field("w", s.q_world_body.w())
      .field("x", s.q_world_body.x())
      .field("y", s.q_world_body.y())
      .field("z", s.q_world_body.z())
      .end_object()
      .xyz("w_body_rad_s", s.w_body_rad_s.x(), s.w_body_rad_s.y(), s.w_body_rad_s.z())
      .field("yaw_rad", std::atan2(x_axis.y(), x_axis.x()))
      .xyz("a_world_m_s2", a.x(), a.y(), a.z())
      .key("rotor_omega_rad_s")
      .begin_array();
  for (const double w : body.rotor_omega_rad_s()) json_.value(w);
  json_.end_array()
      .field("foot_switches", switches)
      .field("motors_on", body.flight_controller().motors_are_on())
      .field("flight_status", static_cast<int>(body.flight_controller().status()))
      .field("battery_soc", body.battery().state_of_charge())
      .end_object();
  write(m->truth, static_cast<std::uint64_t>(t_ns));
  foxglove_->mav_pose(static_cast<std::uint64_t>(t_ns), static_cast<std::size_t>(m - mavs_.data()),
                      s.p_world_m, s.q_world_body);
}

void RunRecording::payload(std::int64_t t_ns, std::string_view mav, const PayloadSample& p) {
  Mav* m = find(mav);
  if (finished_ || !m || m->payload == 0 || !due(t_ns, options_.truth_period_ns, m->payload_due_ns))
    return;
  json_.clear();
  json_.begin_object()
      .field("magnet_commanded", p.magnet_commanded)
      .field("magnet_on", p.magnet_on)
      .field("holding", !p.held.empty())
      .field("held", p.held)
      .field("rod_switch_closed", p.rod_switch_closed)
      .field("rod_length_m", p.rod_length_m)
      .field("bus_off", p.bus_off)
      .field("lidar_distance_cm", static_cast<std::uint64_t>(p.lidar_distance_cm))
      .field("lidar_return", p.lidar_return)
      .field("lidar_sunlight", p.lidar_sunlight);
  if (p.lidar_true_range_m) json_.field("lidar_true_range_m", *p.lidar_true_range_m);
  json_.field("status_sent", p.status_sent)
      .field("magnet_commands", p.magnet_commands)
      .field("command_timeouts", p.command_timeouts)
      .field("rejected", p.rejected)
      .field("dropped_bus_off", p.dropped_bus_off)
      .end_object();
  write(m->payload, static_cast<std::uint64_t>(t_ns));
}

void RunRecording::platform_truth(std::int64_t t_ns, const world::LandingVehicle& vehicle) {
  if (finished_ || platform_ == 0 || !due(t_ns, options_.truth_period_ns, platform_due_ns_)) return;
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  const Eigen::Vector3d p = vehicle.platform_top_world_m(t_s);
  json_.clear();
  json_.begin_object()
      .xyz("p_world_m", p.x(), p.y(), p.z())
      .field("heading_rad", vehicle.pose_at(t_s).heading_rad)
      .field("speed_m_s", vehicle.schedule().speed_m_s(t_s))
      .field("track_s_m", vehicle.track_s_m(t_s))
      .end_object();
  write(platform_, static_cast<std::uint64_t>(t_ns));
  foxglove_->platform_pose(static_cast<std::uint64_t>(t_ns), p, vehicle.pose_at(t_s).heading_rad);
}

devices::FlightControllerObserver RunRecording::fc_observer(std::string_view mav) {
  const std::string id(mav);
  return {.broadcast = [this, id](const dji::FlightData& d,
                                  std::int64_t t_ns) { fc_broadcast(id, d, t_ns); },
          .movement = [this, id](const dji::MovementControl& c, bool clamped,
                                 std::int64_t t_ns) { fc_movement(id, c, clamped, t_ns); }};
}

void RunRecording::fc_broadcast(std::string_view mav, const dji::FlightData& d, std::int64_t t_ns) {
  Mav* m = find(mav);
  if (finished_ || !m) return;
  using I = dji::BroadcastItem;
  json_.clear();
  json_.begin_object().field("flag", static_cast<unsigned>(d.flag));
  if (d.has(I::time)) {
    json_.key("time")
        .begin_object()
        .field("ticks", d.time.ticks)
        .field("ns", d.time.ns)
        .field("sync_flag", static_cast<unsigned>(d.time.sync_flag))
        .end_object();
  }
  if (d.has(I::quaternion)) {
    const auto& q = d.q_ground_body;
    json_.key("quaternion")
        .begin_object()
        .field("w", q.w)
        .field("x", q.x)
        .field("y", q.y)
        .field("z", q.z)
        .end_object();
  }
  if (d.has(I::acceleration))
    json_.xyz("acceleration", d.acceleration.x, d.acceleration.y, d.acceleration.z);
  if (d.has(I::velocity)) {
    const auto& v = d.velocity;
    json_.key("velocity")
        .begin_object()
        .field("x", v.v_ground_m_s.x)
        .field("y", v.v_ground_m_s.y)
        .field("z", v.v_ground_m_s.z)
        .field("healthy", v.healthy)
        .field("sensor_id", static_cast<unsigned>(v.sensor_id))
        .end_object();
  }
  if (d.has(I::angular_rate)) {
    json_.xyz("angular_rate", d.angular_rate_rad_s.x, d.angular_rate_rad_s.y,
              d.angular_rate_rad_s.z);
  }
  if (d.has(I::position)) {
    const auto& p = d.position;
    json_.key("position")
        .begin_object()
        .field("latitude_rad", p.latitude_rad)
        .field("longitude_rad", p.longitude_rad)
        .field("altitude_m", p.altitude_m)
        .field("height_m", p.height_m)
        .field("gps_health", static_cast<unsigned>(p.gps_health))
        .end_object();
  }
  if (d.has(I::magnetometer)) {
    json_.xyz("magnetometer", static_cast<int>(d.magnetometer.x),
              static_cast<int>(d.magnetometer.y), static_cast<int>(d.magnetometer.z));
  }
  if (d.has(I::rc)) {
    json_.key("rc")
        .begin_object()
        .field("roll", static_cast<int>(d.rc.roll))
        .field("pitch", static_cast<int>(d.rc.pitch))
        .field("yaw", static_cast<int>(d.rc.yaw))
        .field("throttle", static_cast<int>(d.rc.throttle))
        .field("mode", static_cast<int>(d.rc.mode))
        .field("gear", static_cast<int>(d.rc.gear))
        .end_object();
  }
  if (d.has(I::gimbal)) {
    json_.key("gimbal")
        .begin_object()
        .field("roll_deg", d.gimbal.roll_deg)
        .field("pitch_deg", d.gimbal.pitch_deg)
        .field("yaw_deg", d.gimbal.yaw_deg)
        .field("limit_bits", static_cast<unsigned>(d.gimbal.limit_bits))
        .end_object();
  }
  if (d.has(I::flight_status)) json_.field("flight_status", static_cast<unsigned>(d.flight_status));
  if (d.has(I::battery)) json_.field("battery_pct", static_cast<unsigned>(d.battery_pct));
  if (d.has(I::control_device)) {
    const auto& c = d.control_device;
    json_.key("control_device")
        .begin_object()
        .field("control_mode", static_cast<unsigned>(c.control_mode))
        .field("device", static_cast<unsigned>(c.device))
        .field("onboard_authority", c.onboard_authority)
        .field("virtual_rc", c.virtual_rc)
        .end_object();
  }
  json_.end_object();
  write(m->broadcast, static_cast<std::uint64_t>(t_ns));
}

namespace {

const char* to_text(dji::HorizontalMode h) {
  switch (h) {
    case dji::HorizontalMode::angle_deg:
      return "angle_deg";
    case dji::HorizontalMode::velocity_m_s:
      return "velocity_m_s";
    case dji::HorizontalMode::position_offset_m:
      return "position_offset_m";
  }
  return "?";
}

const char* to_text(dji::VerticalMode v) {
  switch (v) {
    case dji::VerticalMode::velocity_m_s:
      return "velocity_m_s";
    case dji::VerticalMode::height_m:
      return "height_m";
    case dji::VerticalMode::thrust_pct:
      return "thrust_pct";
  }
  return "?";
}

}  // namespace

void RunRecording::fc_movement(std::string_view mav, const dji::MovementControl& c, bool clamped,
                               std::int64_t t_ns) {
  Mav* m = find(mav);
  if (finished_ || !m) return;
  json_.clear();
  json_.begin_object()
      .field("mode_byte", static_cast<unsigned>(c.mode.to_byte()))
      .field("horizontal", to_text(c.mode.horizontal))
      .field("vertical", to_text(c.mode.vertical))
      .field("yaw_mode", c.mode.yaw == dji::YawMode::rate_deg_s ? "rate_deg_s" : "angle_deg")
      .field("frame", c.mode.frame == dji::HorizontalFrame::body ? "body" : "ground")
      .field("stable", c.mode.stable)
      .field("x", c.x)
      .field("y", c.y)
      .field("z", c.z)
      .field("yaw", c.yaw)
      .field("clamped", clamped)
      .end_object();
  write(m->movement, static_cast<std::uint64_t>(t_ns));
}

namespace {

void link_json(JsonText& j, const transport::VirtualSerialDevice& link) {
  const auto& s = link.stats();
  const auto& to = link.shaper(transport::LinkDirection::to_driver).stats();
  const auto& from = link.shaper(transport::LinkDirection::from_driver).stats();
  j.key("link")
      .begin_object()
      .field("connected", link.connected())
      .field("bytes_to_driver", s.bytes_to_driver)
      // Not bytes_from_driver: how far the rig has read ahead of what the
      // device took depends on wall-clock timing (the device's own counters,
      // parser_bytes, say what arrived), and the recording must not.
      .field("bytes_unread_dropped", s.bytes_unread_dropped)
      .field("disconnects", s.disconnects)
      .field("to_driver_lost", to.bytes_lost)
      .field("to_driver_corrupted", to.bytes_corrupted)
      .field("from_driver_lost", from.bytes_lost)
      .field("from_driver_corrupted", from.bytes_corrupted)
      .end_object();
}

constexpr const char* kRejectionNames[] = {"rejected_garbage_bytes",  "rejected_bad_header_crc",
                                           "rejected_bad_version",    "rejected_bad_reserved",
                                           "rejected_bad_length",     "rejected_oversize_length",
                                           "rejected_bad_encryption", "rejected_bad_padding",
                                           "rejected_bad_body_crc",   "rejected_no_key"};
static_assert(std::size(kRejectionNames) == static_cast<std::size_t>(dji::Rejection::count_));

}  // namespace

void RunRecording::fc_counters(std::int64_t t_ns, std::string_view mav,
                               const devices::FlightControllerEmulator& fc,
                               const transport::VirtualSerialDevice& link) {
  Mav* m = find(mav);
  if (finished_ || !m || !due(t_ns, options_.counters_period_ns, m->fc_counters_due_ns)) return;
  const auto& c = fc.counters();
  const auto& p = fc.parser_counters();
  json_.clear();
  json_.begin_object().field("device", "fc");
  link_json(json_, link);
  json_.key("counters")
      .begin_object()
      .field("requests", c.requests)
      .field("acks_sent", c.acks_sent)
      .field("acks_resent", c.acks_resent)
      .field("broadcasts_sent", c.broadcasts_sent)
      .field("lost_authority_pushes", c.lost_authority_pushes)
      .field("unknown_commands", c.unknown_commands)
      .field("undecodable_encrypted", c.undecodable_encrypted)
      .field("unexpected_acks", c.unexpected_acks)
      .field("not_activated", c.not_activated)
      .field("movement_accepted", c.movement_accepted)
      .field("movement_ignored", c.movement_ignored)
      .field("movement_clamped", c.movement_clamped)
      .field("movement_timeouts", c.movement_timeouts)
      .field("data_to_mobile", c.data_to_mobile)
      .field("virtual_rc", c.virtual_rc)
      .field("parser_bytes", p.bytes)
      .field("parser_frames", p.frames)
      .field("parser_rejected_frames", p.rejected_frames());
  for (std::size_t i = 0; i < p.rejected.size(); ++i)
    json_.field(kRejectionNames[i], p.rejected[i]);
  json_.end_object().end_object();
  write(m->fc_counters, static_cast<std::uint64_t>(t_ns));
}

void RunRecording::feet_counters(std::int64_t t_ns, std::string_view mav,
                                 const devices::FootSwitchEmulator& feet,
                                 const transport::VirtualSerialDevice& link) {
  Mav* m = find(mav);
  if (finished_ || !m || !due(t_ns, options_.counters_period_ns, m->feet_counters_due_ns)) return;
  json_.clear();
  json_.begin_object().field("device", "feet");
  link_json(json_, link);
  json_.key("counters").begin_object().field("frames", feet.frames()).end_object().end_object();
  write(m->feet_counters, static_cast<std::uint64_t>(t_ns));
}

void RunRecording::downlink(const telemetry::DownlinkMessage& message) {
  if (finished_) return;
  for (std::size_t i = 0; i < mavs_.size(); ++i) {
    if (mavs_[i].id != message.vehicle) continue;
    const double t_s = std::max(message.t_fc_s, 0.0);
    held_.push_back({static_cast<std::uint64_t>(std::llround(t_s * 1e9)), i, message});
    return;
  }
  ++downlink_unknown_vehicle_;
}

void RunRecording::release(std::uint64_t up_to_ns) {
  if (held_.empty()) return;
  std::stable_sort(held_.begin(), held_.end(), [](const Held& a, const Held& b) {
    if (a.t_ns != b.t_ns) return a.t_ns < b.t_ns;
    if (a.mav != b.mav) return a.mav < b.mav;
    return a.message.seq < b.message.seq;
  });
  std::size_t n = 0;
  while (n < held_.size() && held_[n].t_ns <= up_to_ns) {
    write_downlink(mavs_[held_[n].mav], held_[n].t_ns, held_[n].message);
    ++n;
  }
  held_.erase(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(n));
}

void RunRecording::write_downlink(Mav& m, std::uint64_t t_ns, const telemetry::DownlinkMessage& d) {
  json_.clear();
  json_.begin_object()
      .field("seq", d.seq)
      .field("t_fc_s", d.t_fc_s)
      .field("mission_state", d.mission_state)
      .xyz("p_world_m", d.p_world_m[0], d.p_world_m[1], d.p_world_m[2])
      .xyz("v_world_m_s", d.v_world_m_s[0], d.v_world_m_s[1], d.v_world_m_s[2])
      .field("yaw_rad", d.yaw_rad)
      .key("setpoint")
      .begin_object()
      .field("roll_rad", d.setpoint.roll_rad)
      .field("pitch_rad", d.setpoint.pitch_rad)
      .field("climb_m_s", d.setpoint.climb_m_s)
      .field("yaw_rate_rad_s", d.setpoint.yaw_rate_rad_s)
      .end_object();
  if (d.target) {
    json_.key("target")
        .begin_object()
        .key("p_world_m")
        .begin_object()
        .field("x", d.target->p_world_m[0])
        .field("y", d.target->p_world_m[1])
        .end_object()
        .key("v_world_m_s")
        .begin_object()
        .field("x", d.target->v_world_m_s[0])
        .field("y", d.target->v_world_m_s[1])
        .end_object()
        .field("visible", d.target->visible)
        .end_object();
  }
  json_.key("detections").begin_array();
  for (const auto& det : d.detections) {
    json_.begin_object()
        .field("camera", det.camera)
        .field("t_fc_s", det.t_fc_s)
        .key("p_world_m")
        .begin_object()
        .field("x", det.p_world_m[0])
        .field("y", det.p_world_m[1])
        .end_object()
        .field("confidence", det.confidence)
        .field("tracking", det.tracking)
        .end_object();
  }
  json_.end_array();
  if (d.height_offset_m) json_.field("height_offset_m", *d.height_offset_m);
  json_.key("events").begin_array();
  for (const auto& e : d.events) json_.value(e);
  json_.end_array().end_object();
  write(m.downlink, t_ns);

  if (d.mission_state != m.mission_state) {
    json_.clear();
    json_.begin_object()
        .field("kind", "state")
        .field("name", d.mission_state)
        .field("previous", m.mission_state)
        .field("downlink_seq", d.seq)
        .end_object();
    write(m.events, t_ns);
    foxglove_->log(t_ns, LogLevel::info, m.id + "/mission",
                   "state " + d.mission_state +
                       (m.mission_state.empty() ? "" : " (from " + m.mission_state + ")"));
    m.mission_state = d.mission_state;
  }
  for (const auto& e : d.events) {
    json_.clear();
    json_.begin_object()
        .field("kind", "event")
        .field("name", e)
        .field("downlink_seq", d.seq)
        .end_object();
    write(m.events, t_ns);
    foxglove_->log(t_ns, LogLevel::info, m.id + "/mission", "event " + e);
  }
}

void RunRecording::fault_event(std::int64_t t_ns, std::string_view device, std::string_view kind,
                               std::string_view phase) {
  if (finished_) return;
  json_.clear();
  json_.begin_object()
      .field("device", device)
      .field("kind", kind)
      .field("phase", phase)
      .end_object();
  const auto t = static_cast<std::uint64_t>(std::max<std::int64_t>(t_ns, 0));
  write(faults_, t);
  foxglove_->log(t, phase == "end" ? LogLevel::info : LogLevel::warning, "faults",
                 std::string(kind) + " on " + std::string(device) + ": " + std::string(phase));
}

void RunRecording::scene(const SceneGeometry& geometry) {
  if (!finished_) foxglove_->scene(0, geometry);
}

void RunRecording::camera_frame(std::int64_t t_ns, std::string_view mav, std::size_t camera,
                                const ImageView& image) {
  Mav* m = find(mav);
  if (finished_ || !m || t_ns < 0) return;
  foxglove_->camera_frame(static_cast<std::uint64_t>(t_ns),
                          static_cast<std::size_t>(m - mavs_.data()), camera, image);
}

void RunRecording::advance_to(std::int64_t t_ns) {
  if (finished_ || t_ns < 0) return;
  const auto t = static_cast<std::uint64_t>(t_ns);
  if (t >= options_.downlink_hold_ns) release(t - options_.downlink_hold_ns);
  recorder_.advance_to(t);
}

void RunRecording::finish(std::int64_t t_end_ns) {
  if (finished_) return;
  const auto t = static_cast<std::uint64_t>(std::max<std::int64_t>(t_end_ns, 0));
  if (t >= options_.downlink_hold_ns) release(t - options_.downlink_hold_ns);
  downlink_dropped_at_end_ += held_.size();
  held_.clear();
  recorder_.close();
  finished_ = true;
}

std::string RunRecording::summary_json() const {
  const auto& s = recorder_.stats();
  nlohmann::ordered_json messages = nlohmann::ordered_json::object();
  for (const auto& [channel, n] : s.messages_by_channel) messages[topics_.at(channel)] = n;
  const nlohmann::ordered_json j = {{"file", file_.filename().string()},
                                    {"complete", finished_},
                                    {"messages", messages},
                                    {"message_count", s.message_count},
                                    {"chunks", s.chunk_count},
                                    {"bytes", s.bytes_written},
                                    {"write_errors", s.write_errors},
                                    {"downlink_dropped_at_end", downlink_dropped_at_end_},
                                    {"downlink_unknown_vehicle", downlink_unknown_vehicle_},
                                    {"camera_images_failed", foxglove_->images_failed()}};
  return j.dump();
}

}  // namespace rig::record
