// The treasure hunt state machine with the real MPC in a closed loop around the
// point-mass MAV of the landing test (first-order attitude response), disks on
// the ground (some moving), a gripper whose magnet holds a disk it touches, a rod
// switch, a drop box, and a camera that reports what lies in its footprint. The
// truth of the test is the disks' physical state (held, on the ground, in the box),
// never the mission's own account.
#include "autonomy/missions/treasure_hunt_mission.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <random>

#include "autonomy/planning/mpc.hpp"
#include "point_mass_mav.hpp"

namespace autonomy::missions {
namespace {

std::filesystem::path models() {
  const char* s = std::getenv("HILRIG_SOURCE_DIR");
  return std::filesystem::path(s ? s : ".") / "models";
}

TreasureHuntParams params() {
  return TreasureHuntParams::load_file(models() / "autonomy/treasure_hunt_mission.yaml");
}

struct Disk {
  std::string colour;
  std::array<double, 2> p{};
  std::array<double, 2> v{};  // on a moving base
  bool held = false, in_box = false, in_zone = false;
};

struct HuntOptions {
  bool rod_stuck_open = false;
  double weak_magnet_drop_after_s = -1;  // a held disk falls after this long, once
  // The payload node's bus goes off this long after the first "picked", for bus_off_s: the node
  // hears no command, forces the magnet off 0.5 s later (the disk falls) and reports the
  // command timeout in its first status after the bus is back.
  double bus_off_after_s = -1, bus_off_s = 5.0;
  bool attached_check_blind_carrying = false;
  // A gust pushes the MAV this far sideways, once, the first time it sinks below 0.7 m:
  // the disk leaves the close view.
  double push_low_m = 0;  // no attached answers from the pick to a loss
  bool box_visible = true;
  bool magnet_never_holds = false;
  double battery_drain_per_s = 0;
  // A red marking the detector takes for a disk from 4 m, but not in tracking mode.
  std::optional<std::array<double, 2>> phantom_red;
  bool drop_zone_occupied_until_s = false;
  // The MAV's position estimate errs by a fresh N(0, sigma) per axis every 0.2 s (GNSS
  // epochs); sightings are made from the estimate, as the tracker makes them.
  double position_noise_m = 0;
  bool sightings_from_body = true;  // sightings carry the image's own body-relative offset
  // The MAV's velocity estimate errs by a Gauss-Markov process of this sigma per axis
  // and velocity_error_time_s (the rig's N1: 0.1 m/s, 2 s).
  std::uint64_t seed = 7;  // of the noise
  // The estimate also drifts (Gauss-Markov, per axis): the corrected GNSS's residual.
  double position_drift_m = 0;
  double position_drift_time_s = 30.0;
  double velocity_error_m_s = 0;
  double velocity_error_time_s = 2.0;
  double camera_period_s = 0.02;  // a frame every this long
  double camera_latency_s = 0.0;  // exposed this long before the step that sees it
  // The box as the detector places it from above 5 m is off by this (a height error in
  // the projection; in the rig's arena 1 the box moved by up to 1.5 m between searches):
  // below, it is where it is, and the servo meets the jump on the way down.
  std::array<double, 2> box_offset_high_m{0, 0};
};

struct Hunt {
  std::vector<Disk> disks;
  std::vector<std::string> events;
  std::vector<double> event_t_s;  //!< when each event was sent [s]
  std::string final_state;
  bool finished = false;
  double t_end = 0;
  double max_height_m = 0;
  int in_box() const {
    return std::count_if(disks.begin(), disks.end(), [](auto& d) { return d.in_box; });
  }
  int in_zone() const {
    return std::count_if(disks.begin(), disks.end(), [](auto& d) { return d.in_zone; });
  }
  bool has(const std::string& prefix) const {
    return std::any_of(events.begin(), events.end(),
                       [&](const std::string& e) { return e.rfind(prefix, 0) == 0; });
  }
  int count(const std::string& prefix) const {
    return std::count_if(events.begin(), events.end(),
                         [&](const std::string& e) { return e.rfind(prefix, 0) == 0; });
  }
  //! When the events that start with `prefix` were sent [s].
  std::vector<double> times(const std::string& prefix) const {
    std::vector<double> out;
    for (std::size_t i = 0; i < events.size(); ++i)
      if (events[i].rfind(prefix, 0) == 0) out.push_back(event_t_s[i]);
    return out;
  }
};

// The box inside the drop zone, away from its centre (a release over the centre
// misses it).
std::array<double, 2> box_in(const TreasureHuntParams& p) {
  return {p.drop_zone_centre_world_m[0] + 0.9, p.drop_zone_centre_world_m[1] + 0.8};
}

Hunt hunt(std::vector<Disk> disks, double time_limit_s, const HuntOptions& opt = {},
          TreasureHuntParams p = params()) {
  TreasureHuntMission mission(p);
  planning::Mpc mpc(planning::MpcParameters::load_file(models() / "autonomy/navigation.yaml"));
  PointMassMav mav;
  mav.p = {-38, -23, 0};  // in the start zone
  const std::array<double, 2> box_world = box_in(p);
  std::mt19937_64 rng(opt.seed);
  std::normal_distribution<double> noise(0.0, 0.03);
  constexpr double dt = 0.02;
  Hunt h;
  h.disks = std::move(disks);
  double held_since = -1, bus_off_from = -1, picked_at = -1;
  bool weak_dropped = false, pushed = false;
  bool magnet_on = false;
  PerceptionRequest perception;
  std::array<double, 2> estimate_error{}, velocity_error{}, drift{};
  double next_epoch_s = 0, next_frame_s = 0;
  struct Exposure {
    double t_s;
    std::array<double, 3> p_true, p_estimate;
  };
  std::deque<Exposure> exposures;
  for (double t = 0; t < time_limit_s; t += dt) {
    if (opt.position_noise_m > 0 && t >= next_epoch_s) {
      std::normal_distribution<double> epoch(0.0, opt.position_noise_m);
      estimate_error = {epoch(rng), epoch(rng)};
      next_epoch_s = t + 0.2;
    }
    if (opt.position_drift_m > 0) {
      const double k = dt / opt.position_drift_time_s;
      std::normal_distribution<double> drive(0.0, opt.position_drift_m * std::sqrt(2 * k));
      for (double& e : drift) e += -e * k + drive(rng);
    }
    const std::array<double, 3> p_estimate{mav.p[0] + estimate_error[0] + drift[0],
                                           mav.p[1] + estimate_error[1] + drift[1], mav.p[2]};
    // The frame seen in this step was exposed camera_latency_s ago.
    exposures.push_back({t, mav.p, p_estimate});
    while (exposures.size() > 1 && exposures[1].t_s <= t - opt.camera_latency_s + 1e-9)
      exposures.pop_front();
    const Exposure& image = exposures.front();
    const bool frame = t >= next_frame_s - 1e-9;
    if (frame) next_frame_s = t + opt.camera_period_s;
    // A detection of a centre at `q` (truth) as the tracker makes it: the offset the
    // image measures, placed from the position estimate at the exposure.
    const auto sighting = [&](const std::string& colour, const std::array<double, 2>& q,
                              double score) {
      const std::array<double, 2> from_body{q[0] - image.p_true[0] + noise(rng),
                                            q[1] - image.p_true[1] + noise(rng)};
      ObjectSighting s{
          image.t_s, colour,
          true,      {image.p_estimate[0] + from_body[0], image.p_estimate[1] + from_body[1]},
          score,     {}};
      if (opt.sightings_from_body) s.p_from_body_m = from_body;
      return s;
    };
    if (opt.velocity_error_m_s > 0) {
      const double k = dt / opt.velocity_error_time_s;
      std::normal_distribution<double> drive(0.0, opt.velocity_error_m_s * std::sqrt(2 * k));
      for (double& e : velocity_error) e += -e * k + drive(rng);
    }
    TreasureHuntInputs in;
    in.base.t_s = t;
    in.base.mav.p_world_m = p_estimate;
    in.base.mav.v_world_m_s = {mav.v[0] + velocity_error[0], mav.v[1] + velocity_error[1],
                               mav.v[2]};
    in.base.mav.a_world_m_s2 = mav.a;
    in.base.mav.yaw_rad = mav.yaw;
    in.base.fc_status = mav.status;
    in.base.has_authority = mav.authority;
    in.height_above_ground_m = mav.p[2];
    in.battery_fraction = 1.0 - opt.battery_drain_per_s * t;
    in.drop_zone_occupied = false;
    // The camera: what lies in its footprint (69 x 85 deg), yaw stays near 0.
    const auto& seen_from = image.p_true;
    const double hx = seen_from[2] * std::tan(0.6) - 0.1, hy = seen_from[2] * std::tan(0.74) - 0.1;
    const auto in_view = [&](const std::array<double, 2>& q) {
      return std::fabs(q[0] - seen_from[0]) < hx && std::fabs(q[1] - seen_from[1]) < hy;
    };
    for (const Disk& d : h.disks) {
      if (!frame || d.held || d.in_box || d.in_zone || !in_view(d.p)) continue;
      if (perception.mode == PerceptionRequest::Mode::all_colours && mav.p[2] > 1.0) {
        in.objects.push_back(sighting(d.colour, d.p, 0.9));
      } else if (perception.mode == PerceptionRequest::Mode::track_colour &&
                 d.colour == perception.colour && mav.p[2] > 0.3 &&
                 // The tracking window: around the requested point as the estimated pose
                 // projects it into the image.
                 std::hypot(
                     d.p[0] - image.p_true[0] + image.p_estimate[0] - perception.p_world_m[0],
                     d.p[1] - image.p_true[1] + image.p_estimate[1] - perception.p_world_m[1]) <
                     0.8) {
        in.objects.push_back(sighting(d.colour, d.p, 0.9));
      }
    }
    if (frame && opt.phantom_red && perception.mode == PerceptionRequest::Mode::all_colours &&
        mav.p[2] > 1.0 && in_view(*opt.phantom_red))
      in.objects.push_back(sighting("red", *opt.phantom_red, 0.6));
    // The box detector finds the box wholly in view from 2 m up (c3_perception_evaluation
    // --box-only --box-height 2 --camera-scale 0.5: 10 of 12; from 3 m 19 of 19; from
    // 1.6 m 0 of 2): at the release, 1.3 m over the rim, the servo carries its last image.
    if (frame && perception.mode == PerceptionRequest::Mode::drop_box && opt.box_visible &&
        in_view(box_world) && seen_from[2] > 2.0) {
      const bool high = seen_from[2] > 5.0;
      const std::array<double, 2> from_body{
          box_world[0] - seen_from[0] + noise(rng) + (high ? opt.box_offset_high_m[0] : 0.0),
          box_world[1] - seen_from[1] + noise(rng) + (high ? opt.box_offset_high_m[1] : 0.0)};
      in.drop_box_world_m = std::array<double, 2>{image.p_estimate[0] + from_body[0],
                                                  image.p_estimate[1] + from_body[1]};
      in.drop_box_from_body_m = from_body;
      in.drop_box_stamp_s = image.t_s;
    }
    const bool holding =
        std::any_of(h.disks.begin(), h.disks.end(), [](auto& d) { return d.held; });
    if (perception.attached_check &&
        !(opt.attached_check_blind_carrying && h.has("picked") && !h.has("disk_lost")))
      in.attached = holding;
    if (opt.bus_off_after_s >= 0 && bus_off_from < 0 && picked_at >= 0 &&
        t - picked_at > opt.bus_off_after_s)
      bus_off_from = t;
    const bool bus_off = bus_off_from >= 0 && t >= bus_off_from && t < bus_off_from + opt.bus_off_s;
    in.payload_alive = !bus_off;
    in.magnet_timed_out = bus_off_from >= 0 && t >= bus_off_from + opt.bus_off_s &&
                          t < bus_off_from + opt.bus_off_s + dt;
    // The gripper: the magnet's face at magnet_depth_m under the body origin.
    Disk* under = nullptr;
    for (Disk& d : h.disks)
      if (!d.held && !d.in_box && !d.in_zone &&
          std::hypot(d.p[0] - mav.p[0], d.p[1] - mav.p[1]) < 0.1)
        under = &d;
    const double contact_z = p.magnet_depth_m + (under ? p.disk_top_m : 0.0);
    in.rod_switch_closed = !opt.rod_stuck_open && (mav.p[2] <= contact_z + 0.005 || holding);

    const TreasureHuntOutputs out = mission.step(in);
    h.events.insert(h.events.end(), out.base.events.begin(), out.base.events.end());
    h.event_t_s.insert(h.event_t_s.end(), out.base.events.size(), t);
    if (picked_at < 0 && h.has("picked")) picked_at = t;
    // HUNT_EVENTS=1: every mission event with the MAV's state, for debugging.
    if (std::getenv("HUNT_EVENTS"))
      for (const auto& e : out.base.events)
        std::fprintf(
            stderr, "t %.2f mav %.2f %.2f %.2f mode %d colour %s p %.2f %.2f objs %zu: %s\n", t,
            mav.p[0], mav.p[1], mav.p[2], (int)perception.mode, perception.colour.c_str(),
            perception.p_world_m[0], perception.p_world_m[1], in.objects.size(), e.c_str());
    perception = out.perception;
    magnet_on = out.magnet_on;
    h.final_state = out.base.state;
    switch (out.base.request) {
      case FcRequest::obtain_control:
        mav.authority = true;
        break;
      case FcRequest::motors_on:
        if (mav.status == FcStatus::standby) mav.armed = true;
        break;
      case FcRequest::land:
        mav.status = FcStatus::landing;
        break;
      case FcRequest::motors_off:
        mav.armed = false;
        mav.status = FcStatus::standby;
        break;
      default:
        break;
    }
    if (out.base.finished) {
      h.finished = true;
      h.t_end = t;
      break;
    }
    // Physics of the payload.
    if (under && magnet_on && !opt.magnet_never_holds && mav.p[2] <= contact_z + 0.01) {
      under->held = true;
      held_since = t;
    }
    for (Disk& d : h.disks) {
      if (d.held) {
        d.p = {mav.p[0], mav.p[1]};
        const bool weak = opt.weak_magnet_drop_after_s >= 0 && !weak_dropped &&
                          t - held_since > opt.weak_magnet_drop_after_s;
        const bool forced_off = bus_off && t >= bus_off_from + 0.5;
        if (!magnet_on || weak || forced_off) {
          weak_dropped = weak_dropped || weak;
          d.held = false;
          // It falls from the magnet with the MAV's true velocity and lands in the box
          // only if it clears the walls: its centre within the inner half-width (1 m
          // outer, 2 cm walls) less its own 0.1 m radius (the rig: 0.38 m).
          const double fall_m = std::max(0.0, mav.p[2] - p.magnet_depth_m);
          const double fall_s = std::sqrt(2.0 * fall_m / 9.81);
          for (int i = 0; i < 2; ++i) d.p[i] += mav.v[i] * fall_s;
          constexpr double kClearsTheWallsM = 0.5 - 0.02 - 0.1;
          d.in_box = std::fabs(d.p[0] - box_world[0]) < kClearsTheWallsM &&
                     std::fabs(d.p[1] - box_world[1]) < kClearsTheWallsM;
          d.in_zone =
              !d.in_box &&
              std::fabs(d.p[0] - p.drop_zone_centre_world_m[0]) <= p.drop_zone_half_size_m &&
              std::fabs(d.p[1] - p.drop_zone_centre_world_m[1]) <= p.drop_zone_half_size_m;
        }
      } else if (!d.in_box && !d.in_zone) {
        d.p[0] += d.v[0] * dt, d.p[1] += d.v[1] * dt;
      }
    }
    // The N1: the take-off climb on the ground, the MPC's command in the air, its landing.
    if (mav.status == FcStatus::standby && mav.armed && out.base.climb_rate_m_s &&
        *out.base.climb_rate_m_s > 0) {
      mav.p[2] += *out.base.climb_rate_m_s * dt;
      if (mav.p[2] > 0.3) mav.status = FcStatus::in_air;
    } else if (mav.status == FcStatus::in_air) {
      planning::AttitudeCommand c;
      if (out.base.navigation) c = mpc.step(in.base.mav, *out.base.navigation, out.base.mode);
      if (!out.base.navigation && out.base.climb_rate_m_s)
        c.climb_rate_m_s = *out.base.climb_rate_m_s;
      mav.step(c, dt, 9.81);
      // The rod pushed in to its stop: the MAV rests on the gripper.
      mav.p[2] = std::max(mav.p[2], p.magnet_depth_m - 0.12);
      if (opt.push_low_m > 0 && !pushed && mav.p[2] < 0.7 &&
          perception.mode == PerceptionRequest::Mode::track_colour) {
        mav.p[0] += opt.push_low_m;
        pushed = true;
      }
    } else if (mav.status == FcStatus::landing) {
      mav.p[2] = std::max(0.0, mav.p[2] - 1.0 * dt);
      if (mav.p[2] == 0.0) mav.status = FcStatus::standby, mav.armed = false;
    }
    h.max_height_m = std::max(h.max_height_m, mav.p[2]);
  }
  return h;
}

TEST(TreasureHunt, TheConeNarrowsAsThePaperDrawsIt) {
  const TreasureHuntMission m(params());
  EXPECT_NEAR(m.allowed_alignment_error_m(2.0), 0.48, 1e-12);  // r2 above h2
  EXPECT_NEAR(m.allowed_alignment_error_m(0.8), 0.48, 1e-12);
  EXPECT_NEAR(m.allowed_alignment_error_m(0.6), 0.28, 1e-12);  // halfway: (0.48 + 0.08) / 2
  EXPECT_NEAR(m.allowed_alignment_error_m(0.4), 0.08, 1e-12);  // r1 = 0.8 r
  EXPECT_NEAR(m.allowed_alignment_error_m(0.1), 0.08, 1e-12);  // the cylinder below h1
}

TEST(TreasureHunt, TheSpiralCoversTheSectorLaneByLane) {
  const TreasureHuntParams p = params();
  const auto w = spiral_waypoints(p.sector, p.lane_spacing_m, p.border_margin_m);
  ASSERT_GT(w.size(), 8u);
  for (const auto& q : w) {
    EXPECT_GE(q[0], p.sector.min_world_m[0] + p.border_margin_m - 1e-9);
    EXPECT_LE(q[0], p.sector.max_world_m[0] - p.border_margin_m + 1e-9);
    EXPECT_GE(q[1], p.sector.min_world_m[1] + p.border_margin_m - 1e-9);
    EXPECT_LE(q[1], p.sector.max_world_m[1] - p.border_margin_m + 1e-9);
  }
  // Every disk in the sector is seen whole from some point of the path: the camera's
  // footprint at the exploration height (69 deg across its narrower side, heading
  // along x) less the disk's radius, taken square on its narrower side.
  const double half_view = p.exploration_height_m * std::tan(0.5 * 69 * M_PI / 180) - 0.1;
  std::vector<std::array<double, 2>> path;
  for (std::size_t i = 1; i < w.size(); ++i) {
    const double len = std::hypot(w[i][0] - w[i - 1][0], w[i][1] - w[i - 1][1]);
    for (double s = 0; s <= len; s += 0.25) {
      const double u = len > 0 ? s / len : 0;
      path.push_back(
          {w[i - 1][0] + u * (w[i][0] - w[i - 1][0]), w[i - 1][1] + u * (w[i][1] - w[i - 1][1])});
    }
  }
  int unseen = 0;
  for (double x = p.sector.min_world_m[0]; x <= p.sector.max_world_m[0]; x += 0.5)
    for (double y = p.sector.min_world_m[1]; y <= p.sector.max_world_m[1]; y += 0.5)
      unseen += std::none_of(path.begin(), path.end(), [&](const auto& q) {
        return std::fabs(q[0] - x) <= half_view && std::fabs(q[1] - y) <= half_view;
      });
  EXPECT_EQ(unseen, 0);
}

TEST(TreasureHunt, LaterRoundsStartAtARandomWaypoint) {
  ExplorationPattern a(spiral_waypoints({{-10, -10}, {10, 10}}, 4, 1), 1);
  ExplorationPattern b(spiral_waypoints({{-10, -10}, {10, 10}}, 4, 1), 2);
  std::vector<std::size_t> starts_a, starts_b;
  for (int round = 0; round < 5; ++round) {
    for (std::size_t i = 0; i < a.size(); ++i) a.advance(), b.advance();
    starts_a.push_back(a.index());
    starts_b.push_back(b.index());
  }
  EXPECT_EQ(a.rounds_completed(), 5);
  EXPECT_NE(starts_a, starts_b);  // seeded: another seed, other starts
  ExplorationPattern again(spiral_waypoints({{-10, -10}, {10, 10}}, 4, 1), 1);
  for (std::size_t i = 0; i < again.size(); ++i) again.advance();
  EXPECT_EQ(again.index(), starts_a.front());  // and the same seed repeats
}

TEST(TreasureHunt, TheSpiralResumesWhereItWasLeft) {
  ExplorationPattern pattern(spiral_waypoints({{-10, -10}, {10, 10}}, 4, 1), 1);
  const auto first = pattern.current();
  pattern.leave_at({-9, -3});
  EXPECT_EQ(pattern.current(), (std::array<double, 2>{-9, -3}));
  pattern.leave_at({5, 5});  // left again on the way back: the lane's gap is still at -3
  EXPECT_EQ(pattern.current(), (std::array<double, 2>{-9, -3}));
  pattern.advance();  // back there: on to the waypoint it was flying to
  EXPECT_EQ(pattern.current(), first);
  EXPECT_EQ(pattern.index(), 0u);
  for (std::size_t i = 0; i < pattern.size(); ++i) pattern.advance();
  EXPECT_EQ(pattern.rounds_completed(), 1);  // the resume point is not a waypoint of the round
}

// Two disks on the spiral's first lane: the second lies beyond where the first made
// the MAV leave the lane, far from the straight line from the drop zone to the lane's
// end. Flown straight there after the delivery, it is found a round (minutes) later;
// resuming where the exploration was left, at once.
TEST(TreasureHunt, AfterADeliveryTheExplorationGoesOnWhereItWasLeft) {
  const Hunt h = hunt({{"red", {-42.5, 0}}, {"blue", {-42.5, 10}}}, 400);
  const auto picked = h.times("picked");
  ASSERT_EQ(picked.size(), 2u) << h.final_state;
  RecordProperty("second_pick_s", std::to_string(picked[1]));
  EXPECT_LT(picked[1], picked[0] + 100.0);
}

TEST(TreasureHunt, ObjectListAssociatesEstimatesVelocityAndSkipsAfterRetries) {
  ObjectList list(params().objects);
  const int a = list.add({0.0, "red", true, {1.0, 1.0}, 0.9, {}});
  EXPECT_EQ(list.add({0.1, "red", true, {1.2, 1.1}, 0.9, {}}), a);
  EXPECT_NE(list.add({0.1, "blue", true, {1.2, 1.1}, 0.9, {}}), a);  // colour matters
  EXPECT_NE(list.add({0.2, "red", true, {5.0, 1.0}, 0.9, {}}), a);   // so does distance
  // A disk on a base at 0.5 m/s along x, seen at 10 Hz.
  int moving = 0;
  for (int i = 0; i <= 20; ++i)
    moving = list.add({10 + 0.1 * i, "yellow", true, {-5 + 0.05 * i, 3}, 0.9, {}});
  const KnownObject* m = list.get(moving);
  ASSERT_TRUE(m);
  EXPECT_TRUE(m->moving);
  EXPECT_NEAR(m->v_world_m_s[0], 0.5, 0.01);
  EXPECT_NEAR(m->predicted(14.0)[0], -5 + 1.0 + 0.5 * 2.0, 0.03);
  EXPECT_FALSE(list.get(a)->moving);
  EXPECT_FALSE(list.failed_pick(a, 0.3));
  EXPECT_TRUE(list.failed_pick(a, 0.4));  // the retry failed too: skipped
  EXPECT_EQ(list.get(a)->status, ObjectStatus::skipped);
  EXPECT_NE(list.nearest_available({1, 1}, 20.0), std::optional<int>(a));
  // Seen once, then 2 s later 2.5 m on (a base at 1.25 m/s, its motion not known yet):
  // the same disk; a green one 6 m from a stale green one is another.
  const int base = list.add({30.0, "yellow", true, {20.0, -10.0}, 0.9, {}});
  EXPECT_EQ(list.add({32.0, "yellow", true, {22.5, -10.0}, 0.9, {}}), base);
  const int g = list.add({30.0, "green", true, {20.0, 10.0}, 0.9, {}});
  EXPECT_NE(list.add({40.0, "green", true, {26.0, 10.0}, 0.9, {}}), g);
}

TEST(TreasureHunt, ASkippedObjectSeenAgainIsTriedOnceMoreAfterAWaitThatDoubles) {
  const ObjectListParams p = params().objects;
  ASSERT_GE(p.max_attempts, 1);
  ObjectList list(p);
  const int a = list.add({0.0, "red", true, {1.0, 1.0}, 0.9, {}});
  for (int i = 0; i < p.max_attempts; ++i) list.failed_pick(a, 10.0);
  ASSERT_EQ(list.get(a)->status, ObjectStatus::skipped);
  const double wait_s = p.retry_skipped_after_s;
  // Seen before the wait is over: still skipped.
  EXPECT_EQ(list.add({10.0 + 0.9 * wait_s, "red", true, {1.1, 1.0}, 0.9, {}}), a);
  EXPECT_EQ(list.get(a)->status, ObjectStatus::skipped);
  EXPECT_FALSE(list.nearest_available({1, 1}, 10.0 + wait_s));
  // Seen after it: available, for one more try.
  EXPECT_EQ(list.add({10.0 + 1.01 * wait_s, "red", true, {1.1, 1.0}, 0.9, {}}), a);
  EXPECT_EQ(list.get(a)->status, ObjectStatus::available);
  EXPECT_EQ(list.nearest_available({1, 1}, 10.0 + wait_s), std::optional<int>(a));
  const double t2 = 20.0 + wait_s;
  EXPECT_TRUE(list.failed_pick(a, t2));
  // Skipped a second time: twice the wait.
  list.add({t2 + 1.5 * wait_s, "red", true, {1.0, 1.0}, 0.9, {}});
  EXPECT_EQ(list.get(a)->status, ObjectStatus::skipped);
  list.add({t2 + 2.01 * wait_s, "red", true, {1.0, 1.0}, 0.9, {}});
  EXPECT_EQ(list.get(a)->status, ObjectStatus::available);
  // Not found where it was looked for (a moving disk gone on): skipped alike, and
  // only a sighting brings it back, not the time alone.
  const double t3 = t2 + 3 * wait_s;
  list.not_found(a, t3);
  EXPECT_EQ(list.get(a)->status, ObjectStatus::skipped);
  EXPECT_FALSE(list.nearest_available({1, 1}, t3 + 100 * wait_s));
  EXPECT_EQ(list.get(a)->status, ObjectStatus::skipped);
  // A delivered object never comes back.
  list.delivered(a);
  EXPECT_NE(list.add({t3 + 100 * wait_s, "red", true, {1.0, 1.0}, 0.9, {}}), a);
}

//! Time from each "confirmed" to its "contact", summed [s].
double descent_s(const Hunt& h) {
  const auto start = h.times("confirmed"), end = h.times("contact");
  double total = 0;
  for (std::size_t i = 0; i < std::min(start.size(), end.size()); ++i) total += end[i] - start[i];
  return total;
}

// Eight noise seeds of one hunt: the descents' time, the failed picks and the disks in
// the box, summed.
struct OverSeeds {
  double descents_s = 0;
  int failed = 0, in_box = 0;
};
OverSeeds over_seeds(HuntOptions o, double time_limit_s, const TreasureHuntParams& p = params()) {
  const std::vector<Disk> disks{{"red", {-30, -22}}, {"green", {-20, -10}}, {"blue", {-10, 5}}};
  OverSeeds total;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    o.seed = seed;
    const Hunt h = hunt(disks, time_limit_s, o, p);
    total.descents_s += descent_s(h);
    total.failed += h.count("pick_failed");
    total.in_box += h.in_box();
  }
  return total;
}

//! The camera of the servo tests: 10 frames/s, each 0.1 s old when it is seen.
HuntOptions with_a_real_camera(HuntOptions o) {
  o.camera_period_s = 0.1;
  o.camera_latency_s = 0.1;
  return o;
}

// The position estimate moves 0.15 m (sigma) from one GNSS epoch to the next (the rig's
// fused and corrected position: 0.1-0.3 m); a disk's field position carries that noise,
// the image's offset from the MAV does not. Eight noise seeds, three disks each (on this
// machine: 179 s of descents on the image, 220 s on the field position).
TEST(TreasureHunt, TheDescentServosOnTheImageNotOnTheNoisyPositionEstimate) {
  HuntOptions o;
  o.position_noise_m = 0.15;
  const OverSeeds servo = over_seeds(with_a_real_camera(o), 400);
  o.sightings_from_body = false;
  const OverSeeds field = over_seeds(with_a_real_camera(o), 400);
  RecordProperty("descents_servo_s", std::to_string(servo.descents_s));
  RecordProperty("descents_field_s", std::to_string(field.descents_s));
  EXPECT_EQ(servo.in_box, 8 * 3);
  EXPECT_EQ(servo.failed, 0);
  // On the field position the descents are slower, or fail.
  EXPECT_TRUE(field.failed > 0 || field.descents_s > 1.1 * servo.descents_s)
      << field.descents_s << " s against " << servo.descents_s << " s, " << field.failed
      << " failed";
}

// The flight controller's velocity errs by 0.1 m/s for seconds: the MPC flies the
// estimated velocity to the target's and the MAV drifts at the error, and "slower than
// sink_max_speed_m_s relative to the disk" is judged on the error. The servo estimates
// the error from the offset's drift between images. Eight noise seeds, three disks each
// (on this machine: 195 s of descents and no failed pick with the estimate, 281 s and
// 8 failed picks without it).
TEST(TreasureHunt, TheDescentServoEstimatesTheVelocityError) {
  HuntOptions o;
  o.position_noise_m = 0.15;
  o.velocity_error_m_s = 0.1;
  TreasureHuntParams without_estimate = params();
  ASSERT_GT(without_estimate.servo.bias_gain_1_s, 0.0);
  without_estimate.servo.bias_gain_1_s = 0;
  const OverSeeds with = over_seeds(with_a_real_camera(o), 400);
  const OverSeeds without = over_seeds(with_a_real_camera(o), 400, without_estimate);
  RecordProperty("descents_with_s", std::to_string(with.descents_s));
  RecordProperty("descents_without_s", std::to_string(without.descents_s));
  EXPECT_EQ(with.in_box, 8 * 3);
  EXPECT_EQ(with.failed, 0);
  EXPECT_GT(without.failed, 0);
  EXPECT_LT(with.descents_s, 0.8 * without.descents_s)
      << with.descents_s << " s against " << without.descents_s;
}

// The position estimate drifts (Gauss-Markov 1 m, 30 s: 0.26 m/sqrt(s), about the rig's
// atmosphere after the base station's correction): the box found from 8 m has moved in
// the estimate's frame by the release at 1.6 m. Egocentric, on the box's offset from
// the MAV, the disks land in the box (23 of 24; on the box's field position 16).
//
// Disks in the box over eight seeds, with the release on the box servo and on the box's
// field position (a servo never fresh), the estimate noisy and drifting.
struct BoxReleases {
  int servo = 0, field = 0;
};
BoxReleases box_releases(HuntOptions o) {
  o.position_noise_m = 0.15;
  o.position_drift_m = 1.0;
  o.velocity_error_m_s = 0.1;
  TreasureHuntParams field = params();
  EXPECT_GT(field.box_servo.max_image_age_s, 0.0);
  field.box_servo.max_image_age_s = 0;
  const BoxReleases r{over_seeds(with_a_real_camera(o), 500).in_box,
                      over_seeds(with_a_real_camera(o), 500, field).in_box};
  ::testing::Test::RecordProperty("in_box_servo", r.servo);
  ::testing::Test::RecordProperty("in_box_field", r.field);
  return r;
}

TEST(TreasureHunt, TheReleaseAimsAtTheBoxAsTheImagesSawItFromTheMav) {
  const BoxReleases r = box_releases({});
  EXPECT_GE(r.servo, 22) << "of 24";
  EXPECT_LE(r.field + 3, r.servo);
}

// The detector places the box 0.67 m off from above 5 m (a height error in the
// projection) and right below: the servo takes the jump on the way down (in the
// rig's arena 1 the box moved by up to 1.5 m between searches) and still puts the
// disks over the box, where they clear the walls falling with the MAV's true velocity.
TEST(TreasureHunt, ABoxSeenOffFromHighUpIsFollowedOnTheWayDown) {
  HuntOptions o;
  o.box_offset_high_m = {0.6, -0.3};
  const BoxReleases r = box_releases(o);
  EXPECT_GE(r.servo, 20) << "of 24";
  EXPECT_LE(r.field + 3, r.servo);
}

TEST(TreasureHunt, PicksADiskAndDropsItIntoTheBox) {
  const Hunt h = hunt({{"red", {-30, -22}}}, 400);
  EXPECT_EQ(h.in_box(), 1) << h.final_state;
  EXPECT_TRUE(h.has("confirmed red"));
  EXPECT_TRUE(h.has("contact"));
  EXPECT_TRUE(h.has("picked red"));
  EXPECT_TRUE(h.has("drop_box_found"));
  EXPECT_FALSE(h.has("pick_failed"));
  EXPECT_LT(h.max_height_m, 9.0);
  // With nothing left after the rounds, the MAV lands at home.
  const Hunt two = hunt({{"red", {-30, -22}}, {"blue", {10, 5}}}, 1200);
  EXPECT_EQ(two.in_box(), 2);
  EXPECT_TRUE(two.finished);
  EXPECT_EQ(two.final_state, "done");
}

TEST(TreasureHunt, ARodSwitchStuckOpenStopsOnTheSafetyHeight) {
  HuntOptions o;
  o.rod_stuck_open = true;
  const Hunt h = hunt({{"green", {-30, -22}}}, 400, o);
  EXPECT_TRUE(h.has("safety_height"));
  EXPECT_FALSE(h.has("contact"));
  EXPECT_EQ(h.in_box(), 1);
}

TEST(TreasureHunt, ADiskThatFallsIsNoticedFoundAgainAndDelivered) {
  HuntOptions o;
  o.weak_magnet_drop_after_s = 4.0;  // on the way to the drop zone
  const Hunt h = hunt({{"blue", {-30, -22}}}, 500, o);
  EXPECT_TRUE(h.has("disk_lost"));
  EXPECT_EQ(h.count("picked blue"), 2);
  EXPECT_EQ(h.in_box(), 1);
}

// The node's bus off during the carry: the disk falls at the node's command timeout. With
// a camera that cannot tell, the status's timeout bit alone says the disk is gone; the
// mission goes back for it rather than releasing nothing over the box.
TEST(TreasureHunt, AMagnetTimedOutOnTheNodeMeansTheDiskFell) {
  HuntOptions o;
  o.bus_off_after_s = 1.0;
  o.attached_check_blind_carrying = true;
  const Hunt h = hunt({{"blue", {-30, -22}}}, 500, o);
  EXPECT_TRUE(h.has("disk_lost #1 (magnet timed out)"));
  EXPECT_EQ(h.count("picked blue"), 2);
  EXPECT_EQ(h.in_box(), 1);
  EXPECT_EQ(h.count("released"), 1) << "nothing released over the box before the retry";
}

// Pushed off the disk low down, out of the camera's close view: the MAV climbs back over
// where it saw it, finds it again and picks it in the same attempt.
TEST(TreasureHunt, ADiskLostFromTheCloseViewIsFoundAgainByClimbing) {
  HuntOptions o;
  o.push_low_m = 0.45;
  const Hunt h = hunt({{"red", {-30, -22}}}, 400, o);
  EXPECT_FALSE(h.has("pick_failed")) << h.count("pick_failed");
  EXPECT_EQ(h.count("confirmed red"), 1);
  EXPECT_EQ(h.in_box(), 1);
}

TEST(TreasureHunt, AnUnpickableDiskIsTriedTwiceSkippedThenTriedAgainLater) {
  HuntOptions o;
  o.magnet_never_holds = true;
  const Hunt h = hunt({{"yellow", {-30, -22}}}, 300, o);
  // Tried twice, skipped; tried once more when seen again a minute later, skipped
  // again; then not before two minutes more.
  const auto failed = h.times("pick_failed not_attached");
  const auto skipped = h.times("pick_failed not_attached #1 (skipped)");
  ASSERT_GE(failed.size(), 3U);
  ASSERT_GE(skipped.size(), 2U);
  EXPECT_EQ(skipped[0], failed[1]);
  EXPECT_EQ(skipped[1], failed[2]);
  const double wait_s = params().objects.retry_skipped_after_s;
  EXPECT_GE(failed[2] - failed[1], wait_s);
  if (failed.size() > 3) {
    EXPECT_GE(failed[3] - failed[2], 2 * wait_s);
  }
  EXPECT_FALSE(h.has("picked"));
}

TEST(TreasureHunt, AFalseDetectionIsSkippedWhenTrackingDoesNotSeeIt) {
  HuntOptions o;
  o.phantom_red = std::array<double, 2>{-34.0, -24.0};  // near the start, seen first
  const Hunt h = hunt({{"blue", {-30, -22}}}, 400, o);
  // Skipped when not confirmed; looked at again only after waits that double.
  const auto not_confirmed = h.times("not_confirmed");
  ASSERT_GE(not_confirmed.size(), 1U);
  const double wait_s = params().objects.retry_skipped_after_s;
  for (std::size_t i = 1; i < not_confirmed.size(); ++i)
    EXPECT_GE(not_confirmed[i] - not_confirmed[i - 1], wait_s * (1 << (i - 1))) << i;
  EXPECT_FALSE(h.has("pick_failed"));  // nothing was tried on it
  EXPECT_EQ(h.in_box(), 1);
}

TEST(TreasureHunt, WithoutTheBoxTheDiskGoesToTheZoneCentre) {
  HuntOptions o;
  o.box_visible = false;
  const Hunt h = hunt({{"red", {-30, -22}}}, 400, o);
  EXPECT_TRUE(h.has("drop_box_not_found"));
  EXPECT_EQ(h.in_box(), 0);
  EXPECT_EQ(h.in_zone(), 1);
}

TEST(TreasureHunt, AMovingDiskIsIntercepted) {
  Disk d{"yellow", {-28, -20}, {0.3, 0.0}};  // 1.1 km/h, as the paper's bases
  const Hunt h = hunt({d}, 400);
  EXPECT_TRUE(h.has("picked yellow"));
  EXPECT_EQ(h.in_box(), 1);
}

TEST(TreasureHunt, ALowBatteryBringsTheMavHome) {
  HuntOptions o;
  o.battery_drain_per_s = 0.8 / 60.0;  // 20 % left after a minute
  const Hunt h = hunt({{"red", {30, 20}}}, 400, o);
  EXPECT_TRUE(h.has("battery_low"));
  EXPECT_TRUE(h.finished);
  EXPECT_EQ(h.final_state, "done");
}

}  // namespace
}  // namespace autonomy::missions
