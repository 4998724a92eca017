#include "rig/scenario/physical_checks.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rig/world/figure_eight_track.hpp"
#include "rig/world/landing_vehicle.hpp"
#include "rig/world/treasure_hunt_arena.hpp"

namespace rig::scenario {

using firmware_bridge::params::ParameterError;
using firmware_bridge::params::ParameterNode;

namespace {

// Where a vehicle's `key` is written in the scenario, for messages.
std::string where(const Scenario& s, std::size_t index, const std::string& key) {
  const auto node = ParameterNode::load_file(s.file).child("vehicles").element(index);
  return (node.has(key) ? node.child(key).where() : node.where()) + ": " + node.path() + "." + key;
}

[[noreturn]] void fail(const Scenario& s, std::size_t index, const std::string& key,
                       const std::string& what) {
  throw ParameterError(where(s, index, key) + ": " + what);
}

std::string metres(double v) {
  std::ostringstream o;
  o << v << " m";
  return o.str();
}

// Footprint radius of a model: half the motor-to-motor diagonal plus a
// propeller, which is about half an arm long (13-inch propellers on the
// Matrice 100's 0.325 m arms).
double footprint_radius_m(const Scenario& s, std::size_t i,
                          const std::filesystem::path& models_dir) {
  const auto file = models_dir / "vehicles" / (s.vehicles[i].model + ".yaml");
  if (!std::filesystem::is_regular_file(file))
    fail(s, i, "model",
         "expected a model in " + (models_dir / "vehicles").string() + ", got no file " +
             file.string());
  const double wheelbase_m = ParameterNode::load_file(file).child("airframe").number("wheelbase_m");
  return 0.75 * wheelbase_m;
}

void check_inside_arena(const Scenario& s, std::size_t i, const world::ArenaParams& arena) {
  const Eigen::Vector3d& p = s.vehicles[i].start_p_world_m;
  const double half_x = arena.length_x_m / 2;
  const double half_y = arena.width_y_m / 2;
  if (std::abs(p.x()) > half_x || std::abs(p.y()) > half_y || p.z() < 0.0 ||
      p.z() > kMaxStartHeightM) {
    std::ostringstream o;
    o << "expected a start inside the arena '" << s.arena << "' (|x| <= " << half_x
      << ", |y| <= " << half_y << ", 0 <= z <= " << kMaxStartHeightM << "), got [" << p.x() << ", "
      << p.y() << ", " << p.z() << "]";
    fail(s, i, "start_p_world_m", o.str());
  }
}

// Closest approach of the track's centre line to `p` (sampled every 0.1 m).
double distance_to_track_m(const world::FigureEightTrack& track, const Eigen::Vector2d& p) {
  double best = INFINITY;
  for (double s_m = 0.0; s_m < track.length_m(); s_m += 0.1)
    best = std::min(best, (track.pose_at(s_m).p_world_m - p).norm());
  return best;
}

void check_clear_of_vehicle(const Scenario& s, std::size_t i, const world::ArenaParams& arena,
                            double radius_m) {
  const auto& lv = arena.landing_vehicle;
  const Eigen::Vector3d& p = s.vehicles[i].start_p_world_m;
  if (p.z() > lv.platform_top_height_m + radius_m) return;  // above it: the vehicle passes below
  const world::FigureEightTrack track(lv.track);
  const double clearance_m = lv.chassis_box_m.y() / 2 + radius_m;
  const double d_m = distance_to_track_m(track, p.head<2>());
  if (d_m < clearance_m) {
    fail(s, i, "start_p_world_m",
         "expected a start off the landing vehicle's track (at least " + metres(clearance_m) +
             " from its centre line, or above the platform top at " +
             metres(lv.platform_top_height_m) + "), got " + metres(d_m) + " from it");
  }
}

// The rules start every MAV of the treasure hunt in the start zone; the file and its
// layouts must also be valid (every one of them, since --seed picks any).
void check_treasure_hunt(const Scenario& s, const std::filesystem::path& models_dir,
                         const world::ArenaParams& arena) {
  const auto file = models_dir / "arenas" / (s.treasure_hunt + ".yaml");
  if (!std::filesystem::is_regular_file(file))
    ParameterNode::load_file(s.file).fail("treasure_hunt",
                                          "a treasure-hunt arena (no file " + file.string() + ")");
  const auto params =
      world::TreasureHuntArenaParams::load_named(models_dir.string(), s.treasure_hunt);
  for (std::size_t n = 1; n <= params.layout_seeds.size(); ++n) {
    try {
      (void)world::generate_layout(params, arena, static_cast<int>(n));
    } catch (const std::runtime_error& e) {
      throw ParameterError(file.string() + ": layout " + std::to_string(n) + ": " + e.what());
    }
  }
  for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
    if (!params.start_zone.contains(s.vehicles[i].start_p_world_m.head<2>())) {
      std::ostringstream o;
      o << "expected a start inside the treasure hunt's start zone (a " << params.start_zone.size_m
        << " m square centred at [" << params.start_zone.centre_world_m.x() << ", "
        << params.start_zone.centre_world_m.y() << "])";
      fail(s, i, "start_p_world_m", o.str());
    }
  }
}

}  // namespace

void check_against_models(const Scenario& scenario, const std::filesystem::path& models_dir) {
  const auto arena_file = models_dir / "arenas" / (scenario.arena + ".yaml");
  if (!std::filesystem::is_regular_file(arena_file)) {
    const auto node = ParameterNode::load_file(scenario.file);
    node.fail("arena", "an arena in " + (models_dir / "arenas").string() + " (no file " +
                           arena_file.string() + ")");
  }
  const auto arena = world::ArenaParams::load_named(models_dir.string(), scenario.arena);
  if (!scenario.treasure_hunt.empty()) check_treasure_hunt(scenario, models_dir, arena);
  std::vector<double> radius_m;
  for (std::size_t i = 0; i < scenario.vehicles.size(); ++i) {
    radius_m.push_back(footprint_radius_m(scenario, i, models_dir));
    check_inside_arena(scenario, i, arena);
    if (scenario.landing_vehicle.enabled) check_clear_of_vehicle(scenario, i, arena, radius_m[i]);
    for (std::size_t j = 0; j < i; ++j) {
      const double d_m =
          (scenario.vehicles[i].start_p_world_m - scenario.vehicles[j].start_p_world_m).norm();
      if (d_m < radius_m[i] + radius_m[j]) {
        fail(scenario, i, "start_p_world_m",
             "expected a start at least " + metres(radius_m[i] + radius_m[j]) + " from " +
                 scenario.vehicles[j].id + " (their footprints overlap), got " + metres(d_m));
      }
    }
  }
}

}  // namespace rig::scenario
