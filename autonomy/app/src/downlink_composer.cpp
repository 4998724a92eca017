#include "autonomy/app/downlink_composer.hpp"

namespace autonomy::app {

namespace telemetry = firmware_bridge::telemetry;

void DownlinkComposer::add_detections(const std::vector<FusedDetection>& fused) {
  detections_.insert(detections_.end(), fused.begin(), fused.end());
  const std::size_t keep = telemetry::kMaxDownlinkDetections;
  if (detections_.size() > keep)
    detections_.erase(detections_.begin(), detections_.end() - static_cast<std::ptrdiff_t>(keep));
}

telemetry::DownlinkMessage DownlinkComposer::compose(const DownlinkSample& sample) {
  telemetry::DownlinkMessage m;
  m.vehicle = vehicle_;
  m.seq = seq_++;
  m.t_fc_s = sample.t_fc_s;
  m.mission_state = sample.mission_state;
  m.p_world_m = sample.mav.p_world_m;
  m.v_world_m_s = sample.mav.v_world_m_s;
  m.yaw_rad = sample.mav.yaw_rad;
  const auto& c = sample.command;
  m.setpoint = {c.roll_rad, c.pitch_rad, c.climb_rate_m_s, c.yaw_rate_rad_s};
  if (sample.target) {
    m.target = telemetry::DownlinkTarget{sample.target->p_world_m, sample.target->v_world_m_s,
                                         sample.target->visible};
  }
  for (const auto& d : detections_) {
    m.detections.push_back(
        {d.camera_id, d.stamp_s, {d.p_world_m.x(), d.p_world_m.y()}, d.confidence, d.tracking});
  }
  detections_.clear();
  m.height_offset_m = sample.height_offset_m;
  m.events = std::move(events_);
  events_.clear();
  return m;
}

}  // namespace autonomy::app
