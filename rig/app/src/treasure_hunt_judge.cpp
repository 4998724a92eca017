#include "rig/app/treasure_hunt_judge.hpp"

#include <algorithm>
#include <cstdio>

#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::app {

using firmware_bridge::params::ParameterNode;

namespace {

std::size_t colour_index(const std::string& c) {
  if (c == "red") return 0;
  if (c == "green") return 1;
  if (c == "blue") return 2;
  return 3;
}

}  // namespace

TreasureHuntField TreasureHuntField::of(const world::TreasureHuntArena& arena) {
  const auto& l = arena.layout();
  TreasureHuntField f{.drop_zone = l.drop_zone,
                      .box = arena.params().box,
                      .box_centre_world_m = l.box_centre_world_m,
                      .box_yaw_rad = l.box_yaw_rad,
                      .layout = l.number};
  for (std::size_t i = 0; i < l.disks.size(); ++i)
    f.disks.push_back({l.disks[i].name, l.disks[i].colour, arena.base_of_disk(i).has_value()});
  return f;
}

TreasureHuntJudgeParams TreasureHuntJudgeParams::load_file(const std::filesystem::path& file) {
  const auto n = ParameterNode::load_file(file);
  TreasureHuntJudgeParams p;
  p.crash_tilt_deg = n.number("crash_tilt_deg", 0.0, 180.0);
  const auto pts = n.child("points");
  p.points = {pts.number("red", 0.0, 1000.0), pts.number("green", 0.0, 1000.0),
              pts.number("blue", 0.0, 1000.0), pts.number("yellow", 0.0, 1000.0)};
  p.moving_points = pts.number("moving", 0.0, 1000.0);
  p.zone_fraction = pts.number("zone_fraction", 0.0, 1.0);
  p.trial_time_s = n.number("trial_time_s", 1.0, 86400.0);
  p.ceiling_m = n.number("ceiling_m", 1.0, 1000.0);
  p.rest_speed_m_s = n.number("rest_speed_m_s", 1e-4, 10.0);
  p.rest_time_s = n.number("rest_time_s", 0.0, 60.0);
  p.pick_attempt_height_m = n.number("pick_attempt_height_m", 0.1, 20.0);
  p.pick_attempt_end_height_m = n.number("pick_attempt_end_height_m", 0.1, 50.0);
  if (p.pick_attempt_end_height_m <= p.pick_attempt_height_m)
    n.fail("pick_attempt_end_height_m", "a height above pick_attempt_height_m");
  return p;
}

TreasureHuntJudge::TreasureHuntJudge(TreasureHuntJudgeParams params, TreasureHuntField field,
                                     double time_limit_s)
    : params_(params),
      field_(std::move(field)),
      time_limit_s_(std::min(time_limit_s, params.trial_time_s)),
      disks_(field_.disks.size()) {}

double TreasureHuntJudge::value_of(std::size_t i) const {
  const auto& d = field_.disks[i];
  return d.moving ? params_.moving_points : params_.points[colour_index(d.colour)];
}

const char* TreasureHuntJudge::name_of(Place p) {
  switch (p) {
    case Place::field:
      return "field";
    case Place::held:
      return "held";
    case Place::falling:
      return "falling";
    case Place::box:
      return "box";
    case Place::zone:
      return "zone";
    case Place::dropped:
      return "dropped_outside";
    case Place::lost:
      return "lost";
  }
  return "?";
}

// A disk not held is judged where it comes to rest: in the box, in the zone, or
// (just released) dropped or lost outside. A disk at rest elsewhere is on the field.
void TreasureHuntJudge::settle(std::size_t i, const DiskSample& d, double t_s) {
  DiskState& s = disks_[i];
  s.p_world_m = d.p_world_m;
  // At rest: it has stayed within rest_speed x rest_time of where it was rest_time ago.
  // The mean speed, not the instantaneous one: a disk on the box's floor plate jitters in
  // ODE's box contact at millimetres and centimetres per second without going anywhere.
  const double reach_m = params_.rest_speed_m_s * params_.rest_time_s;
  if (s.rest_since_s < 0 || (d.p_world_m - s.rest_anchor_m).norm() > reach_m) {
    s.rest_since_s = t_s;
    s.rest_anchor_m = d.p_world_m;
    return;
  }
  if (t_s - s.rest_since_s < params_.rest_time_s) return;
  Place now = Place::field;
  if (world::inside_drop_box(field_.box, field_.box_centre_world_m, field_.box_yaw_rad,
                             d.p_world_m)) {
    now = Place::box;
  } else if (field_.drop_zone.contains(d.p_world_m.head<2>())) {
    now = Place::zone;
  } else if (s.place == Place::falling) {
    now = s.released_by_magnet_off ? Place::dropped : Place::lost;
    ++(now == Place::dropped ? dropped_outside_ : lost_);
  } else if (s.place == Place::dropped || s.place == Place::lost) {
    now = s.place;  // still where it fell
  }
  if (now != s.place) {
    const bool delivered = now == Place::box || now == Place::zone;
    s.t_delivered_s =
        delivered ? std::optional<double>(s.t_delivered_s.value_or(t_s)) : std::nullopt;
    if (now == Place::box && s.place == Place::zone) s.t_delivered_s = t_s;  // now in full
    s.place = now;
  }
}

void TreasureHuntJudge::observe(const RunSample& sample) {
  flights_.observe(sample);
  t_s_ = sample.t_s;
  const std::size_t n = sample.mavs.size();
  attempts_.resize(n);
  above_ceiling_.resize(n, false);
  int collisions = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const MavSample& m = sample.mavs[i];
    const double z = m.p_world_m.z();
    max_height_m_ = std::max(max_height_m_, z);
    const bool above = z > params_.ceiling_m;
    if (above && !above_ceiling_[i]) ++ceiling_violations_;
    above_ceiling_[i] = above;
    collisions += m.collisions;
    Attempt& a = attempts_[i];
    if (!a.active && m.magnet_on && z < params_.pick_attempt_height_m) a = {true, false};
    if (a.active) {
      for (const auto& d : sample.disks) a.held = a.held || d.held_by == static_cast<int>(i);
      if (z > params_.pick_attempt_end_height_m || !m.magnet_on) {
        if (!a.held) ++failed_picks_;
        a.active = false;
      }
    }
  }
  collisions_ = std::max(collisions_, collisions);
  for (std::size_t i = 0; i < disks_.size() && i < sample.disks.size(); ++i) {
    const DiskSample& d = sample.disks[i];
    DiskState& s = disks_[i];
    if (d.held_by >= 0) {
      if (s.place != Place::held) {
        // Caught again while still falling (a weak magnet lets go and pulls it back
        // within a few steps): the same pick, not another.
        if (s.place != Place::falling) ++picks_;
        s.ever_picked = true;
        s.place = Place::held;
        s.t_delivered_s.reset();
      }
      s.p_world_m = d.p_world_m;
      s.rest_since_s = -1;
      s.holder = static_cast<std::size_t>(d.held_by);
      continue;
    }
    if (s.place == Place::held) {
      // The magnet's state at the release: off is a drop the mission chose, on is a
      // disk that fell off (weak magnet, a knock).
      s.place = Place::falling;
      s.released_by_magnet_off = s.holder >= n || !sample.mavs[s.holder].magnet_on;
    }
    settle(i, d, sample.t_s);
  }
  if (!t_all_delivered_s_ && !disks_.empty() && delivered() == static_cast<int>(disks_.size()))
    t_all_delivered_s_ = sample.t_s;
}

std::optional<Verdict> TreasureHuntJudge::verdict(const RunSample& s, const ProcessStates& p) {
  if (auto v = basestation_crash(p)) return v;
  for (std::size_t i = 0; i < s.mavs.size(); ++i) {
    if (auto v = crash_of(i, s, p, flights_, params_.crash_tilt_deg)) return v;
  }
  char detail[160];
  if (t_all_delivered_s_) {
    std::snprintf(detail, sizeof detail, "all %zu disks delivered at %.1f s: %.1f of %.1f points",
                  disks_.size(), *t_all_delivered_s_, points(), max_points());
    return Verdict{.outcome = "completed", .detail = detail, .success = true};
  }
  for (std::size_t i = 0; i < s.mavs.size(); ++i) {
    if (i < p.autonomy.size() && p.autonomy[i] && p.autonomy[i]->ok())
      return Verdict{
          .outcome = "aborted",
          .detail = "autonomy of " + s.mavs[i].id + " ended before every disk was delivered"};
  }
  if (s.t_s >= time_limit_s_) {
    std::snprintf(detail, sizeof detail,
                  "time limit of %.0f s reached: %d of %zu disks delivered, %.1f of %.1f points",
                  time_limit_s_, delivered(), disks_.size(), points(), max_points());
    return Verdict{.outcome = "time_limit", .detail = detail};
  }
  return std::nullopt;
}

double TreasureHuntJudge::points() const {
  double sum = 0;
  for (std::size_t i = 0; i < disks_.size(); ++i) {
    if (disks_[i].place == Place::box) sum += value_of(i);
    if (disks_[i].place == Place::zone) sum += params_.zone_fraction * value_of(i);
  }
  return sum;
}

double TreasureHuntJudge::max_points() const {
  double sum = 0;
  for (std::size_t i = 0; i < disks_.size(); ++i) sum += value_of(i);
  return sum;
}

int TreasureHuntJudge::delivered() const {
  return static_cast<int>(std::count_if(disks_.begin(), disks_.end(), [](const DiskState& d) {
    return d.place == Place::box || d.place == Place::zone;
  }));
}

int TreasureHuntJudge::objects_picked() const {
  return static_cast<int>(std::count_if(disks_.begin(), disks_.end(),
                                        [](const DiskState& d) { return d.ever_picked; }));
}

nlohmann::json TreasureHuntJudge::report() const {
  nlohmann::json deliveries = nlohmann::json::array();
  nlohmann::json disks = nlohmann::json::array();
  for (std::size_t i = 0; i < disks_.size(); ++i) {
    const DiskState& s = disks_[i];
    const auto& f = field_.disks[i];
    const double value = s.place == Place::box    ? value_of(i)
                         : s.place == Place::zone ? params_.zone_fraction * value_of(i)
                                                  : 0.0;
    if (s.t_delivered_s)
      deliveries.push_back({{"disk", f.name},
                            {"colour", f.colour},
                            {"moving", f.moving},
                            {"t_s", *s.t_delivered_s},
                            {"in", s.place == Place::box ? "box" : "zone"},
                            {"points", value}});
    disks.push_back({{"name", f.name},
                     {"colour", f.colour},
                     {"moving", f.moving},
                     {"place", name_of(s.place)},
                     {"picked", s.ever_picked},
                     {"points", value},
                     {"p_world_m", {s.p_world_m.x(), s.p_world_m.y(), s.p_world_m.z()}}});
  }
  std::sort(deliveries.begin(), deliveries.end(),
            [](const auto& a, const auto& b) { return a["t_s"] < b["t_s"]; });
  const nlohmann::json table = {
      {"red", params_.points[0]},        {"green", params_.points[1]},
      {"blue", params_.points[2]},       {"yellow", params_.points[3]},
      {"moving", params_.moving_points}, {"zone_fraction", params_.zone_fraction}};
  return {
      {"layout", field_.layout},
      {"points", points()},
      {"max_points", max_points()},
      {"points_table", table},
      {"objects", disks_.size()},
      {"delivered", delivered()},
      {"delivered_in_box", std::count_if(disks_.begin(), disks_.end(),
                                         [](const DiskState& d) { return d.place == Place::box; })},
      {"deliveries", deliveries},
      {"objects_picked", objects_picked()},
      {"picks", picks_},
      {"failed_picks", failed_picks_},
      {"dropped_outside", dropped_outside_},
      {"lost", lost_},
      {"collisions", collisions_},
      {"ceiling_m", params_.ceiling_m},
      {"ceiling_violations", ceiling_violations_},
      {"max_height_m", max_height_m_},
      {"time_limit_s", time_limit_s_},
      {"t_all_delivered_s",
       t_all_delivered_s_ ? nlohmann::json(*t_all_delivered_s_) : nlohmann::json(nullptr)},
      {"t_end_s", t_s_},
      {"disks", disks}};
}

}  // namespace rig::app
