#include "rig/app/judge.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/app/treasure_hunt_judge.hpp"

namespace rig::app {

using firmware_bridge::params::ParameterNode;

double tilt_deg(const Eigen::Quaterniond& q_world_body) {
  const Eigen::Vector3d up = q_world_body * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(up.z(), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

// The tilt counts from the step after the vehicle first reports itself in the
// air, and whenever its rotors turn: standing on uneven ground before take-off is
// no crash, tipping over on the ground with the rotors spinning is.
void FlightLog::observe(const RunSample& sample) {
  airborne_.resize(sample.mavs.size(), false);
  tilt_.resize(sample.mavs.size(), 0.0);
  for (std::size_t i = 0; i < sample.mavs.size(); ++i) {
    const auto& m = sample.mavs[i];
    if (airborne_[i] || m.motors_on) tilt_[i] = std::max(tilt_[i], tilt_deg(m.q_world_body));
    if (m.in_air) airborne_[i] = true;
  }
}

double FlightLog::max_tilt_deg() const {
  return tilt_.empty() ? 0.0 : *std::max_element(tilt_.begin(), tilt_.end());
}

// What ends any run before its goal: a process that died, a MAV that toppled.
std::optional<Verdict> crash_of(std::size_t i, const RunSample& s, const ProcessStates& p,
                                const FlightLog& flights, double crash_tilt_deg) {
  const std::string& id = s.mavs[i].id;
  if (flights.max_tilt_deg(i) > crash_tilt_deg) {
    char detail[96];
    std::snprintf(detail, sizeof detail, " tilted beyond %.0f deg", crash_tilt_deg);
    return Verdict{.outcome = "crashed", .detail = id + detail};
  }
  if (i < p.autonomy.size() && p.autonomy[i] && !p.autonomy[i]->ok())
    return Verdict{.outcome = "crashed",
                   .detail = "autonomy of " + id + " " + p.autonomy[i]->describe()};
  return std::nullopt;
}

std::optional<Verdict> basestation_crash(const ProcessStates& p) {
  if (p.basestation && !p.basestation->ok())
    return Verdict{.outcome = "crashed", .detail = "basestation " + p.basestation->describe()};
  return std::nullopt;
}

namespace {

Verdict timeout(double limit_s, const RunSample& s, const ProcessStates& p) {
  Verdict v{.outcome = "timeout",
            .detail = "time limit of " + std::to_string(static_cast<int>(limit_s)) + " s reached"};
  for (std::size_t i = 0; i < s.mavs.size(); ++i)
    v.detail +=
        "; " + s.mavs[i].id + " in " + (i < p.mission_state.size() ? p.mission_state[i] : "-");
  return v;
}

}  // namespace

LandingJudgeParams LandingJudgeParams::load_file(const std::filesystem::path& file) {
  const auto n = ParameterNode::load_file(file);
  LandingJudgeParams p;
  p.crash_tilt_deg = n.number("crash_tilt_deg", 0.0, 180.0);
  p.touchdown_min_closed_switches =
      static_cast<int>(n.integer("touchdown_min_closed_switches", 1, 8));
  p.landed_min_closed_switches = static_cast<int>(n.integer("landed_min_closed_switches", 1, 8));
  p.platform_height_tolerance_m = n.number("platform_height_tolerance_m", 0.0, 10.0);
  return p;
}

LandingJudge::LandingJudge(LandingJudgeParams params, double platform_radius_m, double time_limit_s)
    : params_(params), platform_radius_m_(platform_radius_m), time_limit_s_(time_limit_s) {}

bool LandingJudge::on_platform(const MavSample& m, const RunSample& s) const {
  if (!s.platform_top_world_m) return false;
  const Eigen::Vector3d& top = *s.platform_top_world_m;
  return m.p_world_m.z() > top.z() - params_.platform_height_tolerance_m &&
         std::hypot(m.p_world_m.x() - top.x(), m.p_world_m.y() - top.y()) < platform_radius_m_;
}

// Touchdown is the first contact over the platform; landing is rotors off on
// enough feet, on the platform or beside it.
std::optional<Verdict> LandingJudge::landing_of(std::size_t i, const RunSample& s,
                                                const ProcessStates& p) {
  const MavSample& m = s.mavs[i];
  const bool airborne = flights_.ever_airborne(i);
  if (airborne && !t_touchdown_s_[i] &&
      m.closed_foot_switches >= params_.touchdown_min_closed_switches && on_platform(m, s))
    t_touchdown_s_[i] = s.t_s;
  if (airborne && !m.motors_on && m.closed_foot_switches >= params_.landed_min_closed_switches) {
    Verdict v{.t_landed_s = s.t_s, .t_touchdown_s = t_touchdown_s_[i]};
    if (s.platform_top_world_m) {
      const Eigen::Vector3d& top = *s.platform_top_world_m;
      v.touchdown_offset_m = std::hypot(m.p_world_m.x() - top.x(), m.p_world_m.y() - top.y());
      if (on_platform(m, s)) {
        v.outcome = "landed";
        v.success = true;
        v.detail = m.id + " landed on the moving platform";
        return v;
      }
    }
    v.outcome = "aborted";
    v.detail = m.id + " landed on the ground, not on the platform";
    return v;
  }
  if (i < p.autonomy.size() && p.autonomy[i] && p.autonomy[i]->ok())
    return Verdict{.outcome = "aborted",
                   .detail = "autonomy of " + m.id + " ended without landing on the platform"};
  return std::nullopt;
}

std::optional<Verdict> LandingJudge::verdict(const RunSample& s, const ProcessStates& p) {
  if (auto v = basestation_crash(p)) return v;
  t_touchdown_s_.resize(s.mavs.size());
  for (std::size_t i = 0; i < s.mavs.size(); ++i) {
    if (auto v = crash_of(i, s, p, flights_, params_.crash_tilt_deg)) return v;
    if (auto v = landing_of(i, s, p)) return v;
  }
  if (s.t_s >= time_limit_s_) return timeout(time_limit_s_, s, p);
  return std::nullopt;
}

SurvivalJudge::SurvivalJudge(double crash_tilt_deg, double time_limit_s)
    : crash_tilt_deg_(crash_tilt_deg), time_limit_s_(time_limit_s) {}

std::optional<Verdict> SurvivalJudge::verdict(const RunSample& s, const ProcessStates& p) {
  if (auto v = basestation_crash(p)) return v;
  for (std::size_t i = 0; i < s.mavs.size(); ++i) {
    if (auto v = crash_of(i, s, p, flights_, crash_tilt_deg_)) return v;
  }
  if (s.t_s < time_limit_s_) return std::nullopt;
  Verdict v{.outcome = "completed", .success = true};
  v.detail = "time limit of " + std::to_string(static_cast<int>(time_limit_s_)) +
             " s reached with nothing crashed";
  return v;
}

std::unique_ptr<Judge> make_judge(const std::string& kind, const std::filesystem::path& models_dir,
                                  double platform_radius_m, double time_limit_s,
                                  const TreasureHuntField* field) {
  if (kind == "landing") {
    return std::make_unique<LandingJudge>(
        LandingJudgeParams::load_file(models_dir / "judges/landing.yaml"), platform_radius_m,
        time_limit_s);
  }
  if (kind == "survival") {
    const auto n = ParameterNode::load_file(models_dir / "judges/survival.yaml");
    return std::make_unique<SurvivalJudge>(n.number("crash_tilt_deg", 0.0, 180.0), time_limit_s);
  }
  if (kind == "treasure_hunt") {
    if (field == nullptr)
      throw std::invalid_argument("the treasure_hunt judge needs a treasure-hunt arena");
    return std::make_unique<TreasureHuntJudge>(
        TreasureHuntJudgeParams::load_file(models_dir / "judges/treasure_hunt.yaml"), *field,
        time_limit_s);
  }
  throw std::invalid_argument("unknown judge '" + kind +
                              "' (expected landing, survival or treasure_hunt)");
}

}  // namespace rig::app
