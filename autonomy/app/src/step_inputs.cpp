#include "autonomy/app/step_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace autonomy::app {

std::optional<std::string> correct_position(GnssCorrection& correction, double t_s,
                                            planning::MavState& mav) {
  const auto change = correction.step(t_s);
  std::optional<std::string> line;
  if (change != GnssCorrection::Change::none) {
    const Eigen::Vector2d o = correction.offset_field_m();
    char text[160];
    if (change == GnssCorrection::Change::started) {
      std::snprintf(text, sizeof text,
                    "GNSS corrections from the base station start: offset (%.2f, %.2f) m", o.x(),
                    o.y());
    } else {
      std::snprintf(text, sizeof text,
                    "GNSS corrections stop: none for %.1f s; using the raw GNSS position",
                    correction.params().stale_timeout_s);
    }
    line = text;
  }
  correction.apply(mav);
  return line;
}

std::array<bool, 8> switches_closed(std::uint8_t bits) {
  std::array<bool, 8> closed{};
  for (std::size_t i = 0; i < closed.size(); ++i) closed[i] = (bits >> i) & 1u;
  return closed;
}

missions::MissionInputs mission_inputs(const FcState& s, bool has_authority,
                                       const std::optional<missions::TargetEstimate>& target,
                                       std::optional<std::uint8_t> foot_switch_bits) {
  missions::MissionInputs in;
  in.t_s = s.t_s;
  in.mav = s.mav;
  in.fc_status = s.status;
  in.has_authority = has_authority;
  in.gps_health = s.gps_health;
  in.tilt_rad = std::acos(std::clamp(std::cos(s.roll_rad) * std::cos(s.pitch_rad), -1.0, 1.0));
  in.target = target;
  if (foot_switch_bits) in.foot_switches = switches_closed(*foot_switch_bits);
  return in;
}

}  // namespace autonomy::app
