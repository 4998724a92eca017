#include "rig/app/run_records.hpp"

#include <cmath>

namespace rig::app {

RunRecords::RunRecords(const std::filesystem::path& models_dir,
                       const std::filesystem::path& out_dir, const RunWorld& world,
                       const std::vector<std::unique_ptr<Mav>>& mavs)
    : world_(world), mavs_(mavs) {
  std::vector<std::string> ids;
  for (const auto& m : mavs) ids.push_back(m->setup.id);
  recording_ = std::make_unique<record::RunRecording>(
      out_dir / record::kRunRecordingFile, record::load_run_recording_options(models_dir), ids,
      world.landing_vehicle != nullptr);
  for (const auto& m : mavs)
    m->devices.fc->emulator().set_observer(recording_->fc_observer(m->setup.id));
  series_ = std::make_unique<record::RunSeriesWriter>(out_dir);
  const double hx = world.arena.length_x_m / 2, hy = world.arena.width_y_m / 2;
  series_->shape("arena", {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}}, true);
  if (world.landing_vehicle) {
    std::vector<std::pair<double, double>> track;
    const auto& t = world.landing_vehicle->track();
    for (int i = 0; i <= 400; ++i) {  // 400 points draw the figure eight smoothly
      const auto pose = t.pose_at(t.length_m() * i / 400.0);
      track.emplace_back(pose.p_world_m.x(), pose.p_world_m.y());
    }
    series_->shape("track", track, true);
  }
}

void RunRecords::period(std::int64_t t_ns, std::int64_t period, const GroundStation& ground) {
  for (const auto& m : mavs_) {
    recording_->mav_truth(t_ns, m->setup.id, *m->body);
    recording_->fc_counters(t_ns, m->setup.id, m->devices.fc->emulator(), m->devices.fc->line());
    recording_->feet_counters(t_ns, m->setup.id, m->devices.feet->bridge(),
                              m->devices.feet->line());
  }
  if (world_.landing_vehicle) recording_->platform_truth(t_ns, *world_.landing_vehicle);
  recording_->advance_to(t_ns);
  if (period % 2 == 0) series(t_ns * 1e-9, ground);  // 25 Hz
  if (period % 50 == 0) series_->flush();            // once a second: a crash loses at most that
}

void RunRecords::series(double t_s, const GroundStation& ground) {
  for (std::size_t i = 0; i < mavs_.size(); ++i) {
    const Mav& m = *mavs_[i];
    const auto s = m.body->state();
    const Eigen::Vector3d x = s.q_world_body * Eigen::Vector3d::UnitX();
    series_->pose(t_s, m.setup.id, record::BodyKind::mav, s.p_world_m.x(), s.p_world_m.y(),
                  s.p_world_m.z(), std::atan2(x.y(), x.x()));
    series_->heights(t_s, m.setup.id, m.feet_height_m(), m.adapter->state().height_above_takeoff_m,
                     ground.reports()[i].corrected_height_m, std::nan(""));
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
  recording_->finish(t_ns);
}

}  // namespace rig::app
