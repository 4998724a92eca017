#include "autonomy/app/onboard_app.hpp"

#include <sys/epoll.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <thread>

#include "autonomy/app/command_composition.hpp"
#include "autonomy/app/step_inputs.hpp"
#include "autonomy/perception_tool/camera_catalogue.hpp"
#include "firmware_bridge/transport/uri.hpp"

namespace autonomy::app {

namespace dji = firmware_bridge::dji;
namespace transport = firmware_bridge::transport;
using namespace std::chrono_literals;
using firmware_bridge::params::ParameterNode;

std::atomic<bool> OnboardApp::stop_requested_{false};

namespace {

ParameterNode fc_parameters(const AutonomyConfig& c) {
  return ParameterNode::load_file(c.models_dir / "devices/flight_controller.yaml");
}

drivers::DjiDriverConfig driver_config(const AutonomyConfig& c, const ParameterNode& fc_params) {
  drivers::DjiDriverConfig d;
  d.app_id = c.app_id;
  d.app_key_hex = c.app_key_hex;
  d.bundle_id = "hilrig.autonomy." + c.vehicle;
  d.load_timing(fc_params.child("driver"));
  if (c.control_period_s) d.control_period_s = *c.control_period_s;
  return d;
}

// The configured rate, else the N1's.
std::uint32_t fc_baud(const AutonomyConfig& c, const ParameterNode& fc_params) {
  if (c.fc_baud) return *c.fc_baud;
  return static_cast<std::uint32_t>(fc_params.child("serial").integer("baud_rate", 9600, 1000000));
}

firmware_bridge::field_frame::FieldFrame field_of(const AutonomyConfig& c) {
  return {{c.field_latitude_deg, c.field_longitude_deg, c.field_height_m},
          c.field_x_bearing_deg * std::numbers::pi / 180.0};
}

std::string status_line(const std::string& state, const FcState& s) {
  char line[160];
  std::snprintf(line, sizeof line, "%s: flight status %d, p = (%.2f, %.2f, %.2f) m", state.c_str(),
                static_cast<int>(s.status), s.mav.p_world_m[0], s.mav.p_world_m[1],
                s.mav.p_world_m[2]);
  return line;
}

}  // namespace

OnboardApp::OnboardApp(AutonomyConfig config)
    : config_(std::move(config)),
      fc_params_(fc_parameters(config_)),
      field_(field_of(config_)),
      serial_({.path = config_.fc_device, .baud_rate = fc_baud(config_, fc_params_)}),
      clock_port_(serial_, 500ms),
      driver_(clock_port_, driver_config(config_, fc_params_)),
      step_trigger_(
          control_timing(fc_params_, driver_config(config_, fc_params_), config_.control_period_s)),
      schedule_(ScheduleParams::load(config_.models_dir / "autonomy/onboard.yaml")),
      flight_time_limit_(config_.max_flight_time_s),
      mpc_(planning::MpcParameters::load_file(config_.models_dir / "autonomy/navigation.yaml")),
      mission_(missions::LandingMissionParams::load_file(config_.models_dir /
                                                         "autonomy/landing_mission.yaml")) {
  if (config_.foot_switch_device) {
    const auto node =
        ParameterNode::load_file(config_.models_dir / "devices/foot_switch_bridge.yaml");
    feet_ = std::make_unique<drivers::FootSwitchDriver>(
        drivers::FootSwitchDriverConfig::load(node, *config_.foot_switch_device),
        [](const firmware_bridge::footswitch::SwitchReport&) {});
    feet_->attach(loop_);
  }
  if (config_.payload_bus) {
    // No picking mission yet: read the node's status and keep the magnet commanded off
    // (the node's own timeout would switch it off too if we went silent).
    payload_ = std::make_unique<drivers::PayloadNodeDriver>(
        drivers::PayloadNodeDriverConfig::load(
            ParameterNode::load_file(config_.models_dir / "devices/payload_node.yaml"),
            *config_.payload_bus),
        [this](const firmware_bridge::payload::Status& st) {
          // Every status for the treasure hunt's laser height: the newest one alone can
          // miss the LIDAR's samples (fresh in every other status at 100 Hz).
          if (hunt_) payload_statuses_.push_back(st);
        });
    payload_->set_magnet(false);
    payload_->attach(loop_);
  }
  if (config_.downlink) {
    const auto uri = transport::parse_device_uri(*config_.downlink);
    downlink_.emplace();
    downlink_to_ = transport::UdpAddress{uri.host, uri.port};
    downlink_composer_.emplace(config_.vehicle);
  }
  if (config_.corrections) {
    const auto uri = transport::parse_device_uri(*config_.corrections);
    correction_ = std::make_unique<GnssCorrection>(
        GnssCorrectionParams::load(config_.models_dir / "autonomy/onboard.yaml"), field_);
    corrections_socket_.emplace(transport::UdpAddress{uri.host, uri.port});
    loop_.add_fd(corrections_socket_->fd(), EPOLLIN, [this](std::uint32_t) { read_corrections(); });
  }
  if (!config_.cameras.empty()) {
    tracker_ = std::make_unique<TargetTracker>(
        perception::load_perception_config(config_.models_dir / "autonomy/perception.yaml"),
        estimation::load_estimation_params(config_.models_dir / "autonomy/estimation.yaml"),
        TargetTrackerParams::load(config_.models_dir / "autonomy/onboard.yaml"), config_.cameras,
        field_, config_.perception_synchronous);
    clock_port_.serve_while_waiting([this] { return tracker_->wait_fds(); },
                                    [this] { tracker_->read_cameras(); });
    if (correction_) {
      tracker_->set_position_correction(
          [this](double t_s) { return correction_->offset_field_at(t_s); });
    }
  }
  if (config_.mission == "treasure_hunt") make_treasure_hunt();
  driver_.on_broadcast([this](const drivers::DjiBroadcast& b) { on_broadcast(b); });
  driver_.on_lost_authority([this] { log("flight controller took control authority away"); });
}

void OnboardApp::make_treasure_hunt() {
  const auto& models = config_.models_dir;
  const auto tracker_params = TargetTrackerParams::load(models / "autonomy/onboard.yaml");
  perception_tool::CameraCatalogue cameras(models);
  auto objects = std::make_unique<ObjectTracker>(
      cameras.get(config_.picking_camera->name).model,
      perception::load_object_perception_config(models / "autonomy/object_perception.yaml"),
      perception::load_drop_box_config(models / "autonomy/drop_box.yaml"),
      config_.picking_camera->uri, field_,
      NavigationHistory(tracker_params.history_s, tracker_params.nearest_sample_s),
      config_.perception_synchronous);
  ObjectTracker* raw = objects.get();
  if (correction_)
    raw->set_position_correction([this](double t_s) { return correction_->offset_field_at(t_s); });
  clock_port_.serve_while_waiting([raw] { return raw->wait_fds(); }, [raw] { raw->read_frames(); });
  auto mission =
      missions::TreasureHuntParams::load_file(models / "autonomy/treasure_hunt_mission.yaml");
  if (config_.mission_seed) mission.exploration_seed = *config_.mission_seed;
  hunt_ = std::make_unique<TreasureHuntRunner>(
      mission,
      estimation::LaserHeightParams::load(
          ParameterNode::load_file(models / "autonomy/estimation.yaml").child("laser_height")),
      std::move(objects), tracker_params.body_origin_above_ground_on_feet_m);
}

OnboardApp::~OnboardApp() {
  if (feet_) feet_->detach();
  if (payload_) payload_->detach();
  if (corrections_socket_) loop_.remove_fd(corrections_socket_->fd());
}

void OnboardApp::read_corrections() {
  std::array<std::uint8_t, 2048> buffer{};
  while (const auto n = corrections_socket_->receive(buffer)) {
    const auto before = correction_->counters().malformed + correction_->counters().wrong_field;
    correction_->on_datagram(std::span(buffer.data(), std::min(*n, buffer.size())));
    const auto& c = correction_->counters();
    if (c.malformed + c.wrong_field > before && c.malformed + c.wrong_field <= 3)
      log("GNSS correction refused: " + correction_->last_error());  // the first few only
  }
}

// The payload node's status counters and last status, for the log.
std::string OnboardApp::payload_summary() const {
  const auto& c = payload_->counters();
  char line[256];
  std::snprintf(line, sizeof line,
                "payload node: status %llu, heartbeats %llu, lost status %llu, bad frames %llu, "
                "unknown ids %llu",
                static_cast<unsigned long long>(c.status),
                static_cast<unsigned long long>(c.heartbeats),
                static_cast<unsigned long long>(c.lost_status),
                static_cast<unsigned long long>(c.bad_dlc + c.bad_value),
                static_cast<unsigned long long>(c.unknown_id));
  std::string out = line;
  if (const auto& s = payload_->last_status()) {
    std::snprintf(line, sizeof line, "; rod switch %s, magnet %s, lidar %u cm (status %d)",
                  s->rod_switch_closed ? "closed" : "open", s->magnet_on ? "on" : "off",
                  static_cast<unsigned>(s->lidar_distance_cm), static_cast<int>(s->lidar_status));
    out += line;
  } else {
    out += "; no status yet";
  }
  return out;
}

void OnboardApp::log(const std::string& line) const {
  const auto period = step_trigger_.last_period();
  const double t = period ? step_trigger_.timing().period_start_s(*period) : 0.0;
  std::fprintf(stderr, "[autonomy %s t=%.2f] %s\n", config_.vehicle.c_str(), t, line.c_str());
}

bool OnboardApp::connect() {
  // The device may appear a little after we start (a rig setting up, a USB adapter enumerating).
  for (int attempt = 0; attempt < 100 && !stop_requested_; ++attempt) {
    if (serial_.open()) break;
    std::this_thread::sleep_for(100ms);
  }
  if (!serial_.serial().is_open()) {
    log("cannot open the flight controller at " + config_.fc_device);
    return false;
  }
  for (int attempt = 0; attempt < 20 && !stop_requested_; ++attempt) {
    const auto r = driver_.handshake();
    if (r) {
      const auto& v = driver_.version();
      log("connected to " + (v ? v->hardware + " firmware " + std::to_string(v->firmware >> 24) +
                                     "." + std::to_string((v->firmware >> 16) & 0xFF) + "." +
                                     std::to_string((v->firmware >> 8) & 0xFF) + "." +
                                     std::to_string(v->firmware & 0xFF)
                               : std::string("flight controller")));
      return true;
    }
    log("handshake failed: " + r.message + "; retrying");
  }
  return false;
}

void OnboardApp::on_broadcast(const drivers::DjiBroadcast& b) {
  if (!b.data.has(dji::BroadcastItem::time)) return;
  clock_port_.on_fc_time(
      std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(b.fc_time_s * 1e9))));
  if (tracker_ && b.data.has(dji::BroadcastItem::quaternion)) {
    const auto& merged = *driver_.latest();  // position may come in another frame
    const auto& q = merged.data.q_ground_body;
    FcState s = fc_state_from_broadcast(merged, field_);
    // Uncorrected: the tracker subtracts the correction in effect at each frame's time.
    tracker_->add_navigation(
        {s.t_s, Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized(),
         Eigen::Vector3d(s.mav.p_world_m[0], s.mav.p_world_m[1], s.mav.p_world_m[2])});
  }
  if (hunt_ && b.data.has(dji::BroadcastItem::quaternion)) {
    const auto& merged = *driver_.latest();
    const auto& q = merged.data.q_ground_body;
    const FcState s = fc_state_from_broadcast(merged, field_);
    hunt_->objects().add_navigation(
        {s.t_s, Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized(),
         Eigen::Vector3d(s.mav.p_world_m[0], s.mav.p_world_m[1], s.mav.p_world_m[2])});
  }
  if (const auto period = step_trigger_.on_broadcast(b.data.time.ticks))
    due_steps_.push_back({*period, fc_state_from_broadcast(*driver_.latest(), field_)});
}

void OnboardApp::carry_out(missions::FcRequest r) {
  drivers::DjiResult result;
  switch (r) {
    case missions::FcRequest::none:
      return;
    case missions::FcRequest::obtain_control:
      result = driver_.obtain_control();
      break;
    case missions::FcRequest::motors_on:
      result = driver_.arm(true);
      break;
    case missions::FcRequest::take_off:
      result = driver_.take_off();
      break;
    case missions::FcRequest::land:
      result = driver_.land();
      break;
    case missions::FcRequest::motors_off:
      result = driver_.arm(false);
      break;
  }
  if (!result) log("request failed: " + result.message);
}

// The tracker's part of a step: the target predicted to the step's time, the newest
// detections queued for the downlink, and the visually corrected height in `s`.
std::optional<missions::TargetEstimate> OnboardApp::track_target(FcState& s) {
  if (!tracker_) return std::nullopt;
  auto target = tracker_->step(s.t_s);
  if (downlink_composer_) downlink_composer_->add_detections(tracker_->last_detections());
  // The mission, the MPC and the downlink use the visually corrected height; the N1
  // only gets climb rates, so the offset never reaches it.
  s.mav.p_world_m[2] += tracker_->height_offset_m();
  if (tracker_->height_corrected() && !height_correction_logged_) {
    height_correction_logged_ = true;
    char line[96];
    std::snprintf(line, sizeof line, "visual height correction starts: offset %+.2f m",
                  tracker_->height_offset_m());
    log(line);
  }
  return target;
}

void OnboardApp::log_periodic(const DueWork& due, const FcState& s,
                              const missions::MissionOutputs& out) {
  if (payload_ && due.summary_log) log(payload_summary());
  if (config_.verbose && due.status_log) log(status_line(out.state, s));
  if (config_.verbose && tracker_ && due.summary_log) log("perception: " + tracker_->summary());
}

void OnboardApp::control_step(const DueStep& step) {
  // Foot switches, corrections and anything else stamped before this broadcast. The
  // switches are read directly: a pty's bytes can still sit in the kernel's flip
  // buffer, not yet readable by poll, when the broadcast written after them arrives.
  if (feet_) feet_->read_now();
  loop_.run_once(0ms);
  FcState s = step.state;
  if (correction_) {
    if (const auto line = correct_position(*correction_, s.t_s, s.mav)) log(*line);
  }
  if (!hunt_) last_target_ = track_target(s);
  if (flight_time_limit_.exceeded(s.t_s)) {
    log("flight time limit of " + std::to_string(config_.max_flight_time_s) +
        " s reached: landing");
    carry_out(missions::FcRequest::land);
  }
  if (flight_time_limit_.landing()) {
    driver_.send_movement(
        movement_from_attitude({}));  // the landing task flies; keep the period's frame
    return;
  }
  if (hunt_) {
    hunt_step(step, s);
    return;
  }
  const auto in = mission_inputs(s, driver_.has_authority(), last_target_,
                                 feet_ ? feet_->switches() : std::nullopt);
  const auto out = mission_.step(in);
  finish_step(step, s, out);
}

void OnboardApp::hunt_step(const DueStep& step, FcState s) {
  TreasureHuntStepInputs in;
  in.has_authority = driver_.has_authority();
  in.payload = payload_->last_status();
  in.statuses.swap(payload_statuses_);
  payload_statuses_.clear();
  in.payload_alive = payload_->receiving(transport::Clock::now());
  const auto& b = *driver_.latest();
  if (b.data.has(dji::BroadcastItem::battery)) in.battery_fraction = b.data.battery_pct / 100.0;
  const auto& q = b.data.q_ground_body;
  in.q_ned_frd = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized();
  in.commanded_climb_m_s = last_command_.climb_rate_m_s;
  const auto out = hunt_->step(s, in);
  payload_->set_magnet(out.magnet_on);
  last_target_ = out.target;
  finish_step(step, s, out.base);
}

void OnboardApp::finish_step(const DueStep& step, const FcState& s,
                             const missions::MissionOutputs& out) {
  const DueWork due = schedule_.step(step.period);
  log_periodic(due, s, out);
  for (const auto& e : out.events) {
    log(e);
    if (downlink_composer_) downlink_composer_->add_event(e);
  }
  carry_out(out.request);
  last_command_ = compose_command(
      out, s.status, [&](const planning::NavigationTarget& target, planning::OperationMode mode) {
        auto command = mpc_.step(s.mav, target, mode);
        if (!command.status.ok()) log("MPC: " + command.status.message);
        return command;
      });
  // The downlink goes out before the movement frame: a lockstep rig takes that
  // frame as the step's reply, and then finds the step's downlink already
  // waiting at its radio relay, so the relay stamps it with this period.
  if (due.downlink || !out.events.empty()) send_downlink(s, out);
  driver_.send_movement(movement_from_attitude(last_command_));
  flight_time_limit_.observe(s.t_s, s.status);
  if (out.finished && !finished_) {
    finished_ = true;
    log("mission finished: " + out.outcome);
  }
}

void OnboardApp::send_downlink(const FcState& s, const missions::MissionOutputs& out) {
  if (!downlink_composer_) return;
  DownlinkSample sample;
  sample.t_fc_s = s.t_s;
  sample.mission_state = out.state;
  sample.mav = s.mav;
  sample.command = last_command_;
  sample.target = last_target_;
  if (tracker_ && tracker_->height_corrected())
    sample.height_offset_m = tracker_->height_offset_m();
  // The treasure hunt's laser-corrected height (s.mav already carries it).
  if (hunt_ && hunt_->laser().valid()) sample.height_offset_m = hunt_->laser().offset_m();
  const std::string datagram =
      firmware_bridge::telemetry::encode(downlink_composer_->compose(sample));
  downlink_->send_to(
      *downlink_to_,
      std::span(reinterpret_cast<const std::uint8_t*>(datagram.data()), datagram.size()));
}

void OnboardApp::shutdown() {
  if (tracker_) log("perception: " + tracker_->summary());
  if (hunt_) log(hunt_->summary());
  if (payload_) log(payload_summary());
  if (driver_.has_authority()) {
    driver_.send_movement(movement_from_attitude({}));  // hover first
    const auto r = driver_.release_control();
    log(r ? "released control authority" : "release of control authority failed: " + r.message);
  }
}

int OnboardApp::run() {
  if (!connect()) return 1;
  int exit_code = 0;
  while (!stop_requested_) {
    clock_port_.wait(5ms);
    driver_.poll();
    loop_.run_once(0ms);
    while (!due_steps_.empty() && !stop_requested_) {
      const DueStep step = due_steps_.front();
      due_steps_.pop_front();
      control_step(step);
    }
    if (!driver_.connected()) {
      log("flight controller hung up; reconnecting");
      const auto r = driver_.ensure_connected();
      if (r) log("reconnected");
    }
    if (finished_) break;
  }
  if (stop_requested_) log("stop requested");
  shutdown();
  return exit_code;
}

}  // namespace autonomy::app
