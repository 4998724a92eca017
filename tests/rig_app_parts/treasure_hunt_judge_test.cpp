// The treasure-hunt judge on a scripted world: a real ODE world with one of the
// arenas, disks teleported above the drop box or the zone and left to fall, so
// what is scored is where physics puts them; the expected points come from the
// judge file's table and the disks' colours, the delivery times from the fall.
// A MAV (kinematic, flown along a script) whose real gripper picks the yellow disk
// off its moving base and releases it a metre over the box. Picks, drops, losses,
// failed picks and the ceiling on scripted MAV samples.
#include "rig/app/treasure_hunt_judge.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/payload/gripper.hpp"
#include "rig/vehicle/matrice100.hpp"

namespace {

using rig::app::DiskSample;
using rig::app::MavSample;
using rig::app::ProcessStates;
using rig::app::RunSample;
using rig::app::TreasureHuntField;
using rig::app::TreasureHuntJudge;
using rig::app::TreasureHuntJudgeParams;
namespace world = rig::world;

const std::filesystem::path kModels = HILRIG_TEST_SOURCE_DIR "/models";

TreasureHuntJudgeParams judge_params() {
  return TreasureHuntJudgeParams::load_file(kModels / "judges/treasure_hunt.yaml");
}

double colour_points(const TreasureHuntJudgeParams& p, const TreasureHuntField::Disk& d) {
  if (d.moving) return p.moving_points;
  const std::array<std::string, 4> names{"red", "green", "blue", "yellow"};
  for (std::size_t i = 0; i < 4; ++i)
    if (d.colour == names[i]) return p.points[i];
  return NAN;
}

ProcessStates running() {
  return {.autonomy = {std::nullopt}, .mission_state = {"-"}};
}

// A world with arena `layout`, a judge over it and a MAV standing in the start zone.
struct Hunt {
  world::World w;
  world::TreasureHuntArenaParams params;
  world::TreasureHuntArena arena;
  TreasureHuntJudge judge;
  MavSample mav{.id = "mav1", .p_world_m = {-38, -23, 0.3}};

  explicit Hunt(int layout, double time_limit_s = 1200)
      : w(world::WorldParams::load_default(kModels.string()), 1),
        params(world::TreasureHuntArenaParams::load_named(kModels.string(), "c3_treasure_hunt")),
        arena(w, params,
              world::generate_layout(
                  params, world::ArenaParams::load_named(kModels.string(), "mbzirc2017"), layout)),
        judge(judge_params(), TreasureHuntField::of(arena), time_limit_s) {}

  RunSample sample(int held = -1, int held_by = -1) const {
    RunSample s{.t_s = w.time_s(), .mavs = {mav}};
    for (std::size_t i = 0; i < arena.disks().size(); ++i) {
      const dReal* p = dBodyGetPosition(arena.disks().ode_body(i));
      const dReal* v = dBodyGetLinearVel(arena.disks().ode_body(i));
      s.disks.push_back({.p_world_m = {p[0], p[1], p[2]},
                         .v_world_m_s = {v[0], v[1], v[2]},
                         .held_by = static_cast<int>(i) == held ? held_by : -1});
    }
    return s;
  }
  void run_until(double t_s, int held = -1) {
    while (w.time_s() < t_s) {
      w.step();
      judge.observe(sample(held, 0));
    }
  }
  void teleport(std::size_t disk, const Eigen::Vector3d& p) {
    dBodySetPosition(arena.disks().ode_body(disk), p.x(), p.y(), p.z());
    dBodySetLinearVel(arena.disks().ode_body(disk), 0, 0, 0);
    dBodySetAngularVel(arena.disks().ode_body(disk), 0, 0, 0);
  }
  Eigen::Vector2d box() const { return arena.layout().box_centre_world_m; }
  // The zone's corner farthest from the box, 0.3 m in from both edges.
  Eigen::Vector2d zone_corner() const {
    const auto& z = arena.layout().drop_zone;
    Eigen::Vector2d best = z.centre_world_m;
    for (int sx : {-1, 1})
      for (int sy : {-1, 1}) {
        const Eigen::Vector2d c =
            z.centre_world_m + (0.5 * z.size_m - 0.3) * Eigen::Vector2d(sx, sy);
        if ((c - box()).norm() > (best - box()).norm()) best = c;
      }
    return best;
  }
};

TEST(TreasureHuntJudge, DiskFallenIntoTheBoxScoresItsColourOneInTheZoneHalf) {
  Hunt h(1);
  const auto field = TreasureHuntField::of(h.arena);
  const auto p = judge_params();
  const double drop_m = 0.5;
  h.teleport(0, {h.box().x(), h.box().y(), drop_m});
  const Eigen::Vector2d corner = h.zone_corner();
  h.teleport(1, {corner.x(), corner.y(), drop_m});
  ASSERT_FALSE(h.arena.in_box({corner.x(), corner.y(), 0.01}));
  h.run_until(3.0);
  const double expected = colour_points(p, field.disks[0]) + 0.5 * colour_points(p, field.disks[1]);
  EXPECT_NEAR(h.judge.points(), expected, 1e-9);
  EXPECT_EQ(h.judge.delivered(), 2);
  const auto report = h.judge.report();
  ASSERT_EQ(report["deliveries"].size(), 2u);
  // Delivered when at rest: no earlier than the free fall plus the rest time.
  const double fall_s = std::sqrt(2 * (drop_m - 0.01) / 9.81);
  for (const auto& d : report["deliveries"]) {
    EXPECT_GE(d["t_s"].get<double>(), fall_s + p.rest_time_s - 0.02);
    EXPECT_LT(d["t_s"].get<double>(), fall_s + p.rest_time_s + 1.0);
  }
  EXPECT_EQ(report["deliveries"][0]["in"] == "box" ? report["deliveries"][1]["in"]
                                                   : report["deliveries"][0]["in"],
            "zone");
  EXPECT_EQ(h.judge.objects_picked(), 0);  // teleported, never picked
  EXPECT_FALSE(h.judge.verdict(h.sample(), running()));
}

TEST(TreasureHuntJudge, EveryDiskInTheBoxCompletesWithAllThePoints) {
  Hunt h(2);
  const auto& l = h.arena.layout();
  // A 4 x 4 grid of 0.23 m pitch fits sixteen 0.2 m disks inside the 0.96 m walls.
  const Eigen::Rotation2Dd r(l.box_yaw_rad);
  for (std::size_t i = 0; i < h.arena.disks().size(); ++i) {
    const Eigen::Vector2d offset(0.23 * (static_cast<double>(i % 4) - 1.5),
                                 0.23 * (static_cast<double>(i / 4) - 1.5));
    const Eigen::Vector2d p = h.box() + r * offset;
    h.teleport(i, {p.x(), p.y(), 0.4});
  }
  h.run_until(3.0);
  EXPECT_EQ(h.judge.delivered(), 16);
  EXPECT_NEAR(h.judge.points(), h.judge.max_points(), 1e-9);
  const auto v = h.judge.verdict(h.sample(), running());
  ASSERT_TRUE(v);
  EXPECT_EQ(v->outcome, "completed");
  EXPECT_TRUE(v->success);
  EXPECT_FALSE(h.judge.report()["t_all_delivered_s"].is_null());
}

// A disk carried (scripted: held_by and moved with the MAV) and let go: with the
// magnet switched off outside the zone it is dropped, with the magnet still on it
// was lost; both were picked.
// The gripper of models/devices/gripper.yaml under a Matrice 100 moved by script
// (kinematic: set position and velocity each step, so contacts see its motion).
struct ScriptedPick {
  Hunt h{1};
  rig::vehicle::Matrice100 mav{h.w,
                               rig::vehicle::Matrice100Params::load_default(kModels.string()),
                               "mav1",
                               {-38, -23, 5},
                               0.0};
  rig::payload::GripperParams gp = rig::payload::GripperParams::load(
      firmware_bridge::params::ParameterNode::load_file(kModels / "devices/gripper.yaml"));
  double pivot_z_m =
      firmware_bridge::params::ParameterNode::load_file(kModels / "vehicles/picking_payload.yaml")
          .child("gripper")
          .numbers("pivot_p_body_m", 3)[2];
  rig::payload::Gripper gripper{h.w, mav.ode_body(), {0, 0, pivot_z_m}, gp, "mav1"};
  Eigen::Vector3d p_m{-38, -23, 5};

  ScriptedPick() { dBodySetKinematic(mav.ode_body()); }
  RunSample sample() const {
    RunSample s = h.sample();
    s.mavs[0].p_world_m = p_m;
    s.mavs[0].magnet_on = gripper.magnet_on();
    s.mavs[0].motors_on = s.mavs[0].in_air = true;
    for (std::size_t i = 0; i < s.disks.size(); ++i)
      if (gripper.held_ode_body() == h.arena.disks().ode_body(i)) s.disks[i].held_by = 0;
    return s;
  }
  // One step at position `p` moving at `v`.
  void step(const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
    p_m = p;
    dBodySetPosition(mav.ode_body(), p.x(), p.y(), p.z());
    dBodySetLinearVel(mav.ode_body(), v.x(), v.y(), v.z());
    h.w.step();
    h.judge.observe(sample());
  }
  // Smoothly (smoothstep in time) to `to` in `duration_s`: the hanging disk barely swings.
  void fly_to(const Eigen::Vector3d& to, double duration_s) {
    const Eigen::Vector3d from = p_m;
    const double t0 = h.w.time_s(), dt = h.w.params().step_s;
    while (h.w.time_s() < t0 + duration_s) {
      const double u = std::min(1.0, (h.w.time_s() + dt - t0) / duration_s);
      const double du = 6 * u * (1 - u) / duration_s;
      step(from + (3 * u * u - 2 * u * u * u) * (to - from), du * (to - from));
    }
  }
  // The body's height that puts the extended magnet face `gap_m` above height `z_m`.
  double body_z_for(double z_m, double gap_m) const {
    return z_m + gap_m + gp.length_extended_m - pivot_z_m;
  }
};

TEST(TreasureHuntJudge, AMovingDiskPickedByTheGripperAndDroppedIntoTheBoxScoresItsPoints) {
  ScriptedPick s;
  const auto& l = s.h.arena.layout();
  const std::size_t disk = l.static_count;  // on base 0
  const auto& base = l.bases[0];
  const double top_z = s.h.arena.disks().top_centre_world_m(disk).z();
  // Over the base where it will be in 20 s, then follow it down onto the disk.
  const double t_meet = 20.0;
  const Eigen::Vector2d meet = base.p_world_m(t_meet);
  s.fly_to({meet.x(), meet.y(), s.body_z_for(top_z, 0.3)}, t_meet);
  s.gripper.set_magnet(true);
  double descent_m_s = 0.1;
  while (!s.gripper.held_body() && s.h.w.time_s() < t_meet + 10) {
    const double t = s.h.w.time_s();
    const Eigen::Vector2d p = base.p_world_m(t + s.h.w.params().step_s);
    const Eigen::Vector2d v = base.v_world_m_s(t);
    s.step({p.x(), p.y(), s.p_m.z() - descent_m_s * s.h.w.params().step_s},
           {v.x(), v.y(), -descent_m_s});
  }
  ASSERT_TRUE(s.gripper.held_body()) << "the magnet caught the disk on the moving base";
  s.fly_to({s.p_m.x(), s.p_m.y(), 4.0}, 4.0);
  const Eigen::Vector2d box = l.box_centre_world_m;
  s.fly_to({box.x(), box.y(), s.body_z_for(1.0 + s.h.params.disk.thickness_m, 0.0)}, 30.0);
  s.fly_to(s.p_m, 3.0);  // hover: let the swing die down
  ASSERT_TRUE(s.gripper.held_body()) << "carried all the way";
  s.gripper.set_magnet(false);
  s.fly_to({box.x(), box.y(), 4.0}, 4.0);
  const auto p = judge_params();
  EXPECT_EQ(s.h.judge.picks(), 1);
  EXPECT_EQ(s.h.judge.objects_picked(), 1);
  EXPECT_EQ(s.h.judge.failed_picks(), 0);
  EXPECT_EQ(s.h.judge.lost(), 0);
  EXPECT_EQ(s.h.judge.dropped_outside(), 0);
  EXPECT_EQ(s.h.judge.delivered(), 1);
  EXPECT_NEAR(s.h.judge.points(), p.moving_points, 1e-9);  // in the box: the full points
  const dReal* at = dBodyGetPosition(s.h.arena.disks().ode_body(disk));
  EXPECT_TRUE(s.h.arena.in_box({at[0], at[1], at[2]}));
  EXPECT_EQ(s.h.judge.report()["deliveries"][0]["in"], "box");
}

TEST(TreasureHuntJudge, ReleasesOutsideTheZoneAreDropsOrLossesByTheMagnet) {
  Hunt h(3);
  const Eigen::Vector3d over(10, 10, 1.0);
  ASSERT_FALSE(h.arena.layout().drop_zone.contains(over.head<2>()));
  h.mav.magnet_on = true;
  for (int disk : {0, 1}) {
    for (int k = 0; k < 100; ++k) {  // carried for 0.1 s
      h.teleport(static_cast<std::size_t>(disk), over);
      h.w.step();
      h.judge.observe(h.sample(disk, 0));
    }
    h.mav.magnet_on = disk == 1;  // disk 0: switched off; disk 1: fell off an energised magnet
    h.run_until(h.w.time_s() + 2.0);
    h.mav.magnet_on = true;
  }
  EXPECT_EQ(h.judge.picks(), 2);
  EXPECT_EQ(h.judge.objects_picked(), 2);
  EXPECT_EQ(h.judge.dropped_outside(), 1);
  EXPECT_EQ(h.judge.lost(), 1);
  EXPECT_EQ(h.judge.delivered(), 0);
}

TEST(TreasureHuntJudge, ADescentWithTheMagnetOnThatClimbsAwayEmptyFailed) {
  const auto p = judge_params();
  TreasureHuntJudge judge(p, {.disks = {{"red_1", "red", false}}}, 1200);
  const auto at = [](double t_s, double z_m, bool magnet, int held_by) {
    return RunSample{.t_s = t_s,
                     .mavs = {{.id = "mav1", .p_world_m = {0, 0, z_m}, .magnet_on = magnet}},
                     .disks = {{.p_world_m = {5, 5, 0.01}, .held_by = held_by}}};
  };
  double t = 0;
  // Empty: down to 0.6 m and back up to 3 m.
  for (double z : {4.0, 0.6 * p.pick_attempt_height_m, 3.0}) judge.observe(at(t += 1, z, true, -1));
  EXPECT_EQ(judge.failed_picks(), 1);
  // Holding when it climbs: a pick, no failure.
  judge.observe(at(t += 1, 0.6 * p.pick_attempt_height_m, true, -1));
  judge.observe(at(t += 1, 0.6 * p.pick_attempt_height_m, true, 0));
  judge.observe(at(t += 1, 3.0, true, 0));
  EXPECT_EQ(judge.failed_picks(), 1);
  EXPECT_EQ(judge.picks(), 1);
  // A weak magnet letting the disk go and catching it again for a few steps: one pick.
  for (int k = 0; k < 5; ++k) {
    judge.observe(at(t += 0.001, 3.0, true, -1));
    judge.observe(at(t += 0.001, 3.0, true, 0));
  }
  EXPECT_EQ(judge.picks(), 1);
}

TEST(TreasureHuntJudge, EachClimbAboveTheCeilingIsAViolation) {
  const auto p = judge_params();
  TreasureHuntJudge judge(p, {.disks = {{"red_1", "red", false}}}, 1200);
  double t = 0;
  for (double z : {10.0, p.ceiling_m + 0.5, p.ceiling_m + 1.0, p.ceiling_m - 1, p.ceiling_m + 0.1})
    judge.observe({.t_s = t += 1, .mavs = {{.id = "mav1", .p_world_m = {0, 0, z}}}});
  EXPECT_EQ(judge.ceiling_violations(), 2);
  EXPECT_NEAR(judge.report()["max_height_m"].get<double>(), p.ceiling_m + 1.0, 1e-12);
}

TEST(TreasureHuntJudge, EndsAtTheTrialsTwentyMinutesOrCrashed) {
  const auto p = judge_params();
  TreasureHuntJudge judge(p, {.disks = {{"red_1", "red", false}}}, 5000);
  EXPECT_DOUBLE_EQ(judge.time_limit_s(), p.trial_time_s);
  const MavSample m{.id = "mav1", .p_world_m = {0, 0, 5}, .motors_on = true, .in_air = true};
  const RunSample before{.t_s = p.trial_time_s - 1, .mavs = {m}};
  judge.observe(before);
  EXPECT_FALSE(judge.verdict(before, running()));
  const RunSample end{.t_s = p.trial_time_s, .mavs = {m}};
  const auto v = judge.verdict(end, running());
  ASSERT_TRUE(v);
  EXPECT_EQ(v->outcome, "time_limit");
  EXPECT_FALSE(v->success);
  MavSample tipped = m;
  tipped.q_world_body =
      Eigen::AngleAxisd(p.crash_tilt_deg * M_PI / 180 + 0.1, Eigen::Vector3d::UnitX());
  const RunSample crash{.t_s = 10, .mavs = {tipped}};
  TreasureHuntJudge judge2(p, {.disks = {{"red_1", "red", false}}}, 60);
  judge2.observe(crash);
  const auto c = judge2.verdict(crash, running());
  ASSERT_TRUE(c);
  EXPECT_EQ(c->outcome, "crashed");
}

}  // namespace
