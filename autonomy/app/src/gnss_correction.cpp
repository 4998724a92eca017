#include "autonomy/app/gnss_correction.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::app {

namespace telemetry = firmware_bridge::telemetry;
using firmware_bridge::params::ParameterNode;

GnssCorrectionParams GnssCorrectionParams::load(const std::filesystem::path& onboard_yaml) {
  const auto node = ParameterNode::load_file(onboard_yaml).child("gnss_correction");
  GnssCorrectionParams p;
  p.stale_timeout_s = node.number("stale_timeout_s");
  p.max_field_mismatch_m = node.number("max_field_mismatch_m");
  p.max_bearing_mismatch_deg = node.number("max_bearing_mismatch_deg");
  p.adopt_grid_s = node.number("adopt_grid_s");
  p.blend_s = node.number("blend_s");
  return p;
}

GnssCorrection::GnssCorrection(GnssCorrectionParams params,
                               const firmware_bridge::field_frame::FieldFrame& field)
    : params_(params), field_(field) {}

void GnssCorrection::on_datagram(std::span<const std::uint8_t> datagram) {
  ++counters_.datagrams;
  auto m = telemetry::decode_gnss_correction(datagram, &last_error_);
  if (!m) {
    ++counters_.malformed;
    return;
  }
  const Eigen::Vector3d origin = field_.field_from_geodetic(
      {m->field.latitude_deg, m->field.longitude_deg, m->field.height_m});
  const double bearing_error_deg =
      std::abs(firmware_bridge::field_frame::wrap_pi(
          m->field.x_bearing_deg * std::numbers::pi / 180.0 - field_.x_bearing_rad())) *
      180.0 / std::numbers::pi;
  if (origin.head<2>().norm() > params_.max_field_mismatch_m ||
      bearing_error_deg > params_.max_bearing_mismatch_deg) {
    ++counters_.wrong_field;
    last_error_ = "field: the station announces another field frame";
    return;
  }
  if (m->status != telemetry::CorrectionStatus::correcting) {
    ++counters_.not_correcting;
    return;
  }
  // Ordered by sample time, not seq: a restarted station counts from 0 again.
  if ((last_t_utc_s_ && m->t_utc_s <= *last_t_utc_s_) ||
      (pending_ && m->t_utc_s <= pending_->t_utc_s)) {
    ++counters_.out_of_order;
    return;
  }
  pending_ = std::move(*m);
}

GnssCorrection::Change GnssCorrection::step(double t_s) {
  const bool was_active = active_;
  const long cell = std::lround(std::floor(t_s / params_.adopt_grid_s));
  const bool first_of_cell = !last_grid_cell_ || cell > *last_grid_cell_;
  last_grid_cell_ = cell;
  last_step_s_ = t_s;
  if (pending_ && first_of_cell) {
    const auto& o = *pending_->offset_ned_m;
    const Eigen::Vector2d offset = field_.field_from_ned({o[0], o[1], o[2]}).head<2>();
    // Blended in from the offset in effect; none in effect (or a stale one): at once.
    const bool fresh = adopted_at_s_ && t_s - *adopted_at_s_ <= params_.stale_timeout_s;
    const Eigen::Vector2d from = fresh ? offset_field_at(t_s) : offset;
    adopted_at_s_ = t_s;
    last_t_utc_s_ = pending_->t_utc_s;
    pending_.reset();
    ++counters_.adopted;
    adoptions_.push_back({t_s, from, offset});
    while (adoptions_.size() > 2 && adoptions_.front().t_s < t_s - params_.stale_timeout_s - 5.0)
      adoptions_.pop_front();
  }
  active_ = adopted_at_s_ && t_s - *adopted_at_s_ <= params_.stale_timeout_s;
  if (active_ == was_active) return Change::none;
  if (active_) {
    ++counters_.starts;
    return Change::started;
  }
  ++counters_.stops;
  return Change::stopped;
}

Eigen::Vector2d GnssCorrection::Adoption::at(double t, double blend_s) const {
  const double w = blend_s > 0 ? std::clamp((t - t_s) / blend_s, 0.0, 1.0) : 1.0;
  return from_field_m + w * (offset_field_m - from_field_m);
}

Eigen::Vector2d GnssCorrection::offset_field_m() const {
  return active_ && !adoptions_.empty() ? adoptions_.back().at(last_step_s_, params_.blend_s)
                                        : Eigen::Vector2d::Zero();
}

Eigen::Vector2d GnssCorrection::offset_field_at(double t_s) const {
  for (auto it = adoptions_.rbegin(); it != adoptions_.rend(); ++it) {
    if (it->t_s > t_s) continue;
    if (t_s - it->t_s > params_.stale_timeout_s) return Eigen::Vector2d::Zero();
    return it->at(t_s, params_.blend_s);
  }
  return Eigen::Vector2d::Zero();
}

void GnssCorrection::apply(planning::MavState& mav) const {
  if (!active_) return;
  const Eigen::Vector2d o = offset_field_m();
  mav.p_world_m[0] -= o.x();
  mav.p_world_m[1] -= o.y();
}

}  // namespace autonomy::app
