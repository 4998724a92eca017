#include "rig/app/run_records.hpp"

#include <cmath>

namespace rig::app {

namespace {

//! The figure eight as a closed line (400 points draw it smoothly).
std::vector<Eigen::Vector2d> track_points(const world::LandingVehicle& vehicle) {
  std::vector<Eigen::Vector2d> out;
  const auto& t = vehicle.track();
  for (int i = 0; i < 400; ++i) {
    const auto pose = t.pose_at(t.length_m() * i / 400.0);
    out.emplace_back(pose.p_world_m.x(), pose.p_world_m.y());
  }
  return out;
}

std::vector<std::pair<double, double>> square(const Eigen::Vector2d& c, double half_x,
                                              double half_y, double yaw_rad) {
  const Eigen::Vector2d ex(std::cos(yaw_rad), std::sin(yaw_rad)), ey(-ex.y(), ex.x());
  std::vector<std::pair<double, double>> out;
  for (const auto& [sx, sy] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}) {
    const Eigen::Vector2d p = c + sx * half_x * ex + sy * half_y * ey;
    out.emplace_back(p.x(), p.y());
  }
  return out;
}

}  // namespace

RunRecords::RunRecords(const std::filesystem::path& models_dir,
                       const std::filesystem::path& out_dir, const RunWorld& world,
                       const std::vector<std::unique_ptr<Mav>>& mavs, double record_cameras_hz,
                       record::RecorderTap* tap)
    : world_(world), mavs_(mavs) {
  std::vector<std::string> ids;
  for (const auto& m : mavs) ids.push_back(m->setup.id);
  auto options = record::load_run_recording_options(models_dir);
  if (record_cameras_hz > 0)
    options.foxglove.camera_period_ns =
        static_cast<std::uint64_t>(std::llround(1e9 / record_cameras_hz));
  recording_ = std::make_unique<record::RunRecording>(out_dir / record::kRunRecordingFile, options,
                                                      ids, world.landing_vehicle != nullptr,
                                                      views(record_cameras_hz > 0));
  recording_->set_tap(tap);  // before the first message (the scene)
  for (const auto& m : mavs) {
    m->devices.fc->emulator().set_observer(recording_->fc_observer(m->setup.id));
    if (record_cameras_hz > 0 && m->devices.cameras) {
      const std::string id = m->setup.id;
      m->devices.cameras->cameras().set_frame_observer(
          [this, id](std::size_t camera, std::int64_t t_ns, const render::Image& image) {
            recording_->camera_frame(t_ns, id, camera,
                                     {.width = image.width,
                                      .height = image.height,
                                      .channels = render::bytes_per_pixel(image.format),
                                      .stride = image.stride,
                                      .data = image.data});
          });
    }
  }
  draw_scene();
  series_ = std::make_unique<record::RunSeriesWriter>(out_dir);
  const double hx = world.arena.length_x_m / 2, hy = world.arena.width_y_m / 2;
  series_->shape("arena", {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}}, true);
  if (world.landing_vehicle) {
    std::vector<std::pair<double, double>> track;
    for (const auto& p : track_points(*world.landing_vehicle)) track.emplace_back(p.x(), p.y());
    track.push_back(track.front());
    series_->shape("track", track, true);
  }
  if (world.treasure_hunt) treasure_hunt_shapes();
}

// The top view's treasure hunt (scripts/plot_run.py styles these names): the zones,
// the box, each base's circle, the orange objects and the disks where they start, by colour.
void RunRecords::treasure_hunt_shapes() {
  const auto& hunt = *world_.treasure_hunt;
  const auto& l = hunt.layout();
  for (const auto* zone : {&l.start_zone, &l.drop_zone}) {
    const double h = zone->size_m / 2;
    series_->shape(zone == &l.start_zone ? "start_zone" : "drop_zone",
                   square(zone->centre_world_m, h, h, 0.0), true);
  }
  const auto& box = hunt.params().box;
  series_->shape("drop_box",
                 square(l.box_centre_world_m, box.size_x_m / 2, box.size_y_m / 2, l.box_yaw_rad),
                 true);
  for (std::size_t k = 0; k < l.bases.size(); ++k) {
    std::vector<std::pair<double, double>> circle;
    const auto& b = l.bases[k];
    for (int i = 0; i < 90; ++i) {
      const double a = 2 * M_PI * i / 90;
      circle.emplace_back(b.centre_world_m.x() + b.radius_m * std::cos(a),
                          b.centre_world_m.y() + b.radius_m * std::sin(a));
    }
    series_->shape("moving_base_" + std::to_string(k + 1), circle, true);
  }
  const Eigen::Vector3d& size = hunt.params().orange_size_m;
  for (std::size_t k = 0; k < l.orange.size(); ++k)
    series_->shape(
        "orange_object_" + std::to_string(k + 1),
        square(l.orange[k].centre_world_m, size.x() / 2, size.y() / 2, l.orange[k].yaw_rad), true);
  disk_positions("disks_start");
}

// One shape per colour, a point per disk (not a line: plot_run.py draws markers).
void RunRecords::disk_positions(const char* shape) {
  const auto& disks = world_.treasure_hunt->disks();
  for (const char* colour : {"red", "green", "blue", "yellow"}) {
    std::vector<std::pair<double, double>> points;
    for (std::size_t i = 0; i < disks.size(); ++i) {
      if (disks.placement(i).colour != colour) continue;
      const dReal* p = dBodyGetPosition(disks.ode_body(i));
      points.emplace_back(p[0], p[1]);
    }
    series_->shape(std::string(shape) + "_" + colour, points, false);
  }
}

std::vector<record::MavView> RunRecords::views(bool record_images) const {
  std::vector<record::MavView> out;
  for (const auto& m : mavs_) {
    record::MavView v{.id = m->setup.id};
    if (m->devices.cameras) v.cameras = m->devices.cameras->cameras().views();
    v.payload = m->devices.payload != nullptr;
    for (auto& c : v.cameras) c.record_images = record_images;
    out.push_back(std::move(v));
  }
  return out;
}

void RunRecords::draw_scene() {
  record::SceneGeometry g;
  g.arena_half_x_m = world_.arena.length_x_m / 2;
  g.arena_half_y_m = world_.arena.width_y_m / 2;
  if (world_.landing_vehicle) {
    g.track_world_m = track_points(*world_.landing_vehicle);
    g.platform_size_m = world_.landing_vehicle->params().platform_box_m;
  }
  recording_->scene(g);
}

void RunRecords::period(std::int64_t t_ns, std::int64_t period, const GroundStation& ground) {
  for (const auto& m : mavs_) {
    recording_->mav_truth(t_ns, m->setup.id, *m->body);
    recording_->fc_counters(t_ns, m->setup.id, m->devices.fc->emulator(), m->devices.fc->line());
    recording_->feet_counters(t_ns, m->setup.id, m->devices.feet->bridge(),
                              m->devices.feet->line());
    if (m->devices.payload) recording_->payload(t_ns, m->setup.id, payload_sample(*m));
  }
  if (world_.landing_vehicle) recording_->platform_truth(t_ns, *world_.landing_vehicle);
  recording_->advance_to(t_ns);
  if (period % 2 == 0) series(t_ns * 1e-9, ground);  // 25 Hz
  if (period % 50 == 0) series_->flush();            // once a second: a crash loses at most that
}

record::PayloadSample RunRecords::payload_sample(const Mav& m) const {
  const MavPayload& p = m.devices.payload->payload();
  const auto& gripper = p.gripper();
  const auto& lidar = p.lidar().latest();
  const auto& c = p.node().counters();
  record::PayloadSample s{.magnet_commanded = p.node().magnet_on(),
                          .magnet_on = gripper.magnet_on(),
                          .rod_switch_closed = gripper.rod_switch_closed(),
                          .rod_length_m = gripper.rod_length_m(),
                          .bus_off = p.node().bus_off(),
                          .lidar_distance_cm = lidar.distance_cm,
                          .lidar_return = lidar.status == sensors::LidarReturn::kOk,
                          .lidar_sunlight = lidar.sunlight_false_return,
                          .lidar_true_range_m = p.lidar().true_range_m(),
                          .status_sent = c.status_sent,
                          .magnet_commands = c.commands,
                          .command_timeouts = c.command_timeouts,
                          .rejected = c.rejected,
                          .dropped_bus_off = c.dropped_bus_off};
  if (const auto held = gripper.held_body()) s.held = world_.world->body_name(*held);
  return s;
}

void RunRecords::series(double t_s, const GroundStation& ground) {
  for (std::size_t i = 0; i < mavs_.size(); ++i) {
    const Mav& m = *mavs_[i];
    const auto s = m.body->state();
    const Eigen::Vector3d x = s.q_world_body * Eigen::Vector3d::UnitX();
    series_->pose(t_s, m.setup.id, record::BodyKind::mav, s.p_world_m.x(), s.p_world_m.y(),
                  s.p_world_m.z(), std::atan2(x.y(), x.x()));
    // A picking MAV's LIDAR: the range it reports (as the node sends it; NaN without a
    // return), not attitude-corrected: the picture shows what the mission is given.
    double lidar_m = std::nan("");
    if (m.devices.payload) {
      const auto& sample = m.devices.payload->payload().lidar().latest();
      if (sample.status == sensors::LidarReturn::kOk) lidar_m = sample.distance_cm * 0.01;
    }
    series_->heights(t_s, m.setup.id, m.feet_height_m(), m.adapter->state().height_above_takeoff_m,
                     ground.reports()[i].corrected_height_m, lidar_m);
  }
  if (world_.landing_vehicle) {
    const Eigen::Vector3d p = world_.landing_vehicle->platform_top_world_m(t_s);
    series_->pose(t_s, "landing_platform", record::BodyKind::target, p.x(), p.y(), p.z(),
                  world_.landing_vehicle->pose_at(t_s).heading_rad);
  }
}

void RunRecords::downlink(const DownlinkReceipt& receipt) {
  recording_->downlink(receipt.message);
  if (receipt.state_changed) {
    series_->mission_event(receipt.message.t_fc_s, receipt.message.vehicle,
                           receipt.message.mission_state);
  }
}

void RunRecords::fault_event(double t_s, const std::string& device, std::string_view kind,
                             std::string_view phase) {
  recording_->fault_event(std::llround(t_s * 1e9), device, kind, phase);
}

void RunRecords::finish(std::int64_t t_ns) {
  if (world_.treasure_hunt) disk_positions("disks_end");
  recording_->finish(t_ns);
}

}  // namespace rig::app
