// The gripper against physics: hanging free, gravity extends the rod to 31 cm
// in the time a frictional slide predicts; lowered onto a disk the rod shortens
// by the overlap and the switch closes at its travel; with the magnet on the disk
// is held, lifted and hangs under the face; switched off it falls and lands;
// the pull follows F0 / (1 + gap/g0)^2 and lifts a disk from inside, not outside, the gap
// where it equals the weight; a switched-off magnet exerts nothing; a hold
// loaded beyond the hold force lets go; the swing has the compound pendulum's
// period and decays as exp(-c t / 2I); hovering, the rotors carry the 220 g, and a
// flying MAV picks, carries and drops a disk.
#include "rig/payload/gripper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "payload_fixture.hpp"
#include "rig/world/disks.hpp"

namespace rig::payload {
namespace {

using test::hold_pose;

GripperParams gripper_params() {
  return GripperParams::load(test::load_model("devices/gripper.yaml"));
}
Eigen::Vector3d pivot_p_body_m() {
  const auto v = test::load_model("vehicles/picking_payload.yaml")
                     .child("gripper")
                     .numbers("pivot_p_body_m", 3);
  return {v[0], v[1], v[2]};
}

// A kinematic Matrice 100 (moved by setting its velocity) with the gripper, and
// one disk on the ground at the origin.
struct Picking {
  explicit Picking(double mav_z_m, GripperParams gp = gripper_params(),
                   std::optional<double> rod_length_m = std::nullopt)
      : world(test::physics(), 7),
        mav(world, test::matrice100(), "mav", {0, 0, mav_z_m}, 0.0),
        disks(world, one_disk()),
        gripper(world, mav.ode_body(), pivot_p_body_m(), gp, "mav", rod_length_m) {
    hold_pose(mav.ode_body(), {0, 0, mav_z_m});
  }
  static world::DiskFieldParams one_disk() {
    auto p = world::DiskFieldParams::load_named(test::models_dir(), "treasure_hunt_disks");
    p.disks.resize(1);
    p.disks[0].p_world_m.setZero();
    return p;
  }
  //! Moves the MAV vertically at `v_m_s` for `seconds`, then holds it still.
  void move_vertically(double v_m_s, double seconds) {
    dBodySetLinearVel(mav.ode_body(), 0, 0, v_m_s);
    world.step_until(world.time_s() + seconds);
    dBodySetLinearVel(mav.ode_body(), 0, 0, 0);
  }
  double mav_z() const { return dBodyGetPosition(mav.ode_body())[2]; }
  double disk_top_z() const { return disks.top_centre_world_m(0).z(); }
  //! MAV height that puts the extended magnet face `gap_m` above the disk's top.
  static double z_for_gap(double gap_m) {
    return gap_m + Picking::one_disk().body.thickness_m + gripper_params().length_extended_m -
           pivot_p_body_m().z();
  }

  world::World world;
  vehicle::Matrice100 mav;
  world::Disks disks;
  Gripper gripper;
};

TEST(Gripper, FileHasTheRodLengthsAndMassOfTheHardware) {
  const GripperParams p = gripper_params();
  EXPECT_DOUBLE_EQ(p.length_extended_m, 0.31);
  EXPECT_DOUBLE_EQ(p.length_shortest_m, 0.19);
  EXPECT_DOUBLE_EQ(p.mass_total_kg, 0.22);
  Picking r(3.0);
  EXPECT_NEAR(r.gripper.mass_kg(), 0.22, 1e-12);
}

TEST(Gripper, InconsistentFileIsRefusedWithFileLineAndKey) {
  const auto error_of = [](const std::string& key, const std::string& value) -> std::string {
    YAML::Node root = YAML::Clone(test::load_model("devices/gripper.yaml").yaml());
    root["rod"][key]["value"] = value;
    try {
      GripperParams::load(
          firmware_bridge::params::ParameterNode::load_text(YAML::Dump(root), "gripper.yaml"));
    } catch (const firmware_bridge::params::ParameterError& e) {
      return e.what();
    }
    return "no error";
  };
  // A tube reaching into the magnet at the shortest rod, a shortest rod longer than
  // the extended one, a slide too stiff for gravity to extend.
  const std::string tube = error_of("tube_length_m", "0.18");
  EXPECT_NE(tube.find("gripper.yaml:"), std::string::npos) << tube;
  EXPECT_NE(tube.find("tube_length_m"), std::string::npos) << tube;
  EXPECT_NE(tube.find("length_shortest_m"), std::string::npos) << tube;
  EXPECT_NE(error_of("length_shortest_m", "0.4").find("length_shortest_m"), std::string::npos);
  EXPECT_NE(error_of("friction_n", "5.0").find("friction_n"), std::string::npos);
}

TEST(Gripper, RodHangsExtendedUnderGravityWhenFree) {
  const GripperParams p = gripper_params();
  Picking r(3.0, p, p.length_shortest_m);  // starts pushed in, far above the disk
  EXPECT_NEAR(r.gripper.rod_length_m(), p.length_shortest_m, 1e-12);
  // Frictional slide: the rod falls 0.12 m at g - F/m.
  const double g = r.world.params().gravity_m_s2;
  const double a = g - p.rod_friction_n / p.mass_moving_kg;
  const double travel = p.length_extended_m - p.length_shortest_m;
  const double t_expected = std::sqrt(2.0 * travel / a);
  double t_extended = -1.0;
  while (r.world.time_s() < 1.0) {
    r.world.step();
    if (t_extended < 0 && r.gripper.rod_length_m() > p.length_extended_m - 1e-3)
      t_extended = r.world.time_s();
  }
  EXPECT_NEAR(t_extended, t_expected, 0.05 * t_expected);
  EXPECT_NEAR(r.gripper.rod_length_m(), p.length_extended_m, 1e-3);
  // The geometry agrees: the face hangs 31 cm straight below the ball joint.
  const Eigen::Vector3d d = r.gripper.magnet_face_world_m() - r.gripper.pivot_world_m();
  EXPECT_NEAR(d.norm(), p.length_extended_m, 1e-3);
  EXPECT_NEAR(d.head<2>().norm(), 0.0, 1e-3);
  EXPECT_FALSE(r.gripper.rod_switch_closed());
}

// Swing about the world x axis: the tube and rod set turning about the ball joint
// at `w0_rad_s`, then the angle of the face from the vertical every step.
std::vector<double> swing_angles_rad(const GripperParams& gp, double w0_rad_s, double seconds) {
  Picking r(3.0, gp);
  r.world.step_until(0.2);  // settle at full extension
  const Eigen::Vector3d pivot = r.gripper.pivot_world_m();
  for (dBodyID b : {r.gripper.tube_body(), r.gripper.rod_body()}) {
    const Eigen::Vector3d w(w0_rad_s, 0, 0);
    const dReal* p = dBodyGetPosition(b);
    const Eigen::Vector3d v = w.cross(Eigen::Vector3d(p[0], p[1], p[2]) - pivot);
    dBodySetAngularVel(b, w.x(), w.y(), w.z());
    dBodySetLinearVel(b, v.x(), v.y(), v.z());
  }
  std::vector<double> theta;
  while (r.world.time_s() < 0.2 + seconds) {
    r.world.step();
    const Eigen::Vector3d d = r.gripper.magnet_face_world_m() - pivot;
    theta.push_back(std::atan2(d.y(), -d.z()));
  }
  return theta;
}

// Tube (cylinder from the joint down) and magnet (box at the rod's end) as one
// compound pendulum about the ball joint: moment of inertia and m d.
std::pair<double, double> pendulum_inertia_and_moment(const GripperParams& p) {
  const double m_tube = p.mass_total_kg - p.mass_moving_kg;
  const double d_tube = 0.5 * p.tube_length_m;
  const double i_tube =
      m_tube * (3 * p.tube_radius_m * p.tube_radius_m + p.tube_length_m * p.tube_length_m) / 12.0;
  const double m_mag = p.mass_moving_kg;
  const double d_mag = p.length_extended_m - 0.5 * p.magnet_thickness_m;
  const double i_mag =
      m_mag * (p.magnet_face_m * p.magnet_face_m + p.magnet_thickness_m * p.magnet_thickness_m) /
      12.0;
  const double inertia = i_tube + m_tube * d_tube * d_tube + i_mag + m_mag * d_mag * d_mag;
  return {inertia, m_tube * d_tube + m_mag * d_mag};
}

TEST(Gripper, UndampedSwingHasTheCompoundPendulumsPeriod) {
  GripperParams p = gripper_params();
  p.ball_damping_n_m_s = 0.0;
  const auto [inertia, md] = pendulum_inertia_and_moment(p);
  const double g = test::physics().gravity_m_s2;
  const double period = 2.0 * std::numbers::pi * std::sqrt(inertia / (md * g));
  const auto theta = swing_angles_rad(p, 0.3, 6.0 * period);
  const double h = test::physics().step_s;
  std::vector<double> up;  // upward zero crossings, interpolated [s]
  for (std::size_t k = 1; k < theta.size(); ++k) {
    if (theta[k - 1] < 0.0 && theta[k] >= 0.0)
      up.push_back(h * (k - 1 + theta[k - 1] / (theta[k - 1] - theta[k])));
  }
  ASSERT_GE(up.size(), 5u);
  const double measured = (up.back() - up.front()) / static_cast<double>(up.size() - 1);
  EXPECT_NEAR(measured, period, 0.01 * period);
  // Without damping the amplitude stays.
  const auto peak = [&](std::size_t from, std::size_t to) {
    double m = 0.0;
    for (std::size_t k = from; k < to; ++k) m = std::max(m, std::abs(theta[k]));
    return m;
  };
  const auto n = static_cast<std::size_t>(period / h);
  EXPECT_NEAR(peak(theta.size() - n, theta.size()), peak(0, n), 0.02 * peak(0, n));
}

TEST(Gripper, BallJointDampingDecaysTheSwingAtCOverTwoI) {
  const GripperParams p = gripper_params();
  ASSERT_GT(p.ball_damping_n_m_s, 0.0);
  const auto [inertia, md] = pendulum_inertia_and_moment(p);
  const double g = test::physics().gravity_m_s2;
  const double period = 2.0 * std::numbers::pi * std::sqrt(inertia / (md * g));
  const double decay_1_s = p.ball_damping_n_m_s / (2.0 * inertia);  // envelope e^(-c t / 2I)
  const double span_s = 2.0;
  const auto theta = swing_angles_rad(p, 0.3, span_s + 2.0 * period);
  const double h = test::physics().step_s;
  const auto n = static_cast<std::size_t>(period / h);
  const auto peak = [&](std::size_t from) {
    double m = 0.0;
    for (std::size_t k = from; k < from + n; ++k) m = std::max(m, std::abs(theta[k]));
    return m;
  };
  const double ratio = peak(static_cast<std::size_t>(span_s / h)) / peak(0);
  EXPECT_NEAR(ratio, std::exp(-decay_1_s * span_s), 0.05 * std::exp(-decay_1_s * span_s));
}

TEST(Gripper, LoweringOntoADiskShortensTheRodAndClosesTheSwitch) {
  const GripperParams p = gripper_params();
  Picking r(Picking::z_for_gap(0.05));
  r.world.step_until(0.5);
  EXPECT_FALSE(r.gripper.rod_switch_closed());
  EXPECT_NEAR(r.gripper.rod_length_m(), p.length_extended_m, 1e-3);
  const double z_touch = Picking::z_for_gap(0.0);
  // Down 10 cm at 5 cm/s: the face would end 5 cm inside the disk.
  double z_closed = -1.0;
  dBodySetLinearVel(r.mav.ode_body(), 0, 0, -0.05);
  while (r.world.time_s() < 2.5 - 1e-9) {
    r.world.step();
    if (z_closed < 0 && r.gripper.rod_switch_closed()) z_closed = r.mav_z();
  }
  dBodySetLinearVel(r.mav.ode_body(), 0, 0, 0);
  r.world.step_until(3.0);
  const double overlap = z_touch - r.mav_z();
  ASSERT_NEAR(overlap, 0.05, 1e-3);
  EXPECT_NEAR(r.gripper.rod_length_m(), p.length_extended_m - overlap, 2e-3);
  EXPECT_TRUE(r.gripper.rod_switch_closed());
  // It closed when the shortening passed the switch travel.
  EXPECT_NEAR(z_touch - z_closed, p.switch_shortening_m, 2e-3);
  // The disk still lies on the ground and the face sits on it.
  EXPECT_NEAR(r.disk_top_z(), r.disks.body_params().thickness_m, 1e-3);
  EXPECT_NEAR(r.gripper.magnet_face_world_m().z(), r.disk_top_z(), 1e-3);
}

TEST(Gripper, MagnetOnHoldsTheDiskWhichLiftsAndHangsBelowThenFallsWhenOff) {
  const GripperParams p = gripper_params();
  Picking r(Picking::z_for_gap(0.03));
  r.move_vertically(-0.1, 0.5);  // 2 cm into the disk: the rod gives way
  ASSERT_TRUE(r.gripper.rod_switch_closed());
  r.gripper.set_magnet(true);
  r.world.step_until(r.world.time_s() + 0.1);
  ASSERT_TRUE(r.gripper.held_body());
  EXPECT_EQ(*r.gripper.held_body(), r.disks.body(0));
  r.move_vertically(0.5, 2.0);  // 1 m up
  r.world.step_until(r.world.time_s() + 3.0);
  // Hanging: the rod extended by the disk's weight, the disk's top on the face,
  // straight under the ball joint.
  EXPECT_NEAR(r.gripper.rod_length_m(), p.length_extended_m, 2e-3);
  EXPECT_FALSE(r.gripper.rod_switch_closed());
  const Eigen::Vector3d top = r.disks.top_centre_world_m(0);
  const Eigen::Vector3d pivot = r.gripper.pivot_world_m();
  EXPECT_NEAR(top.z(), pivot.z() - p.length_extended_m, 3e-3);
  EXPECT_NEAR((top - pivot).head<2>().norm(), 0.0, 3e-3);
  EXPECT_GT(top.z(), 0.9);
  EXPECT_LT(dBodyGetLinearVel(r.disks.ode_body(0))[2], 1e-3);
  // Off: it falls freely (1 m in about sqrt(2 h / g)) and lands flat.
  r.gripper.set_magnet(false);
  const double h = top.z() - r.disks.body_params().thickness_m;
  const double t_fall = std::sqrt(2.0 * h / r.world.params().gravity_m_s2);
  const double t0 = r.world.time_s();
  double t_landed = -1.0;
  while (r.world.time_s() < t0 + 2.0) {
    r.world.step();
    if (t_landed < 0 && r.disk_top_z() < r.disks.body_params().thickness_m + 1e-3)
      t_landed = r.world.time_s() - t0;
  }
  EXPECT_FALSE(r.gripper.held_body());
  EXPECT_NEAR(t_landed, t_fall, 0.05 * t_fall);
  EXPECT_NEAR(r.disk_top_z(), r.disks.body_params().thickness_m, 1e-3);
  EXPECT_LT(std::abs(dBodyGetLinearVel(r.disks.ode_body(0))[2]), 1e-2);
}

TEST(Gripper, PullFollowsTheLawByGapAndScalesWithTheWeakMagnetFault) {
  const GripperParams p = gripper_params();
  // The gap from the geometry at the step's start (face and disk top as ODE has
  // them), against the law written out here.
  const auto law_now = [&](const Picking& r) {
    const double gap = r.gripper.magnet_face_world_m().z() - r.disk_top_z();
    const double x = 1.0 + gap / p.magnet_gap_scale_m;
    return gap < p.magnet_range_m ? p.magnet_hold_force_n / (x * x) : 0.0;
  };
  for (const double gap : {0.001, 0.003, 0.008, 0.02, p.magnet_range_m + 0.002}) {
    Picking r(Picking::z_for_gap(gap));
    r.gripper.set_magnet(true);
    const double law = law_now(r);
    r.world.step();
    EXPECT_NEAR(r.gripper.magnet_force_n(), law, 1e-9 * p.magnet_hold_force_n) << gap;
    if (gap >= p.magnet_range_m) {
      EXPECT_EQ(r.gripper.magnet_force_n(), 0.0);
    }
    r.gripper.set_magnet_force_scale(0.5);
    const double law_later = law_now(r);
    r.world.step();
    EXPECT_NEAR(r.gripper.magnet_force_n(), 0.5 * law_later, 1e-9 * p.magnet_hold_force_n) << gap;
  }
}

TEST(Gripper, PullLiftsADiskOnlyWithinTheGapWhereItExceedsTheWeight) {
  const GripperParams p = gripper_params();
  const auto disk = Picking::one_disk().body;
  const double weight = disk.mass_kg * test::physics().gravity_m_s2;
  // F0 / (1 + g*/g0)^2 = m g.
  const double critical = p.magnet_gap_scale_m * (std::sqrt(p.magnet_hold_force_n / weight) - 1.0);
  {
    Picking r(Picking::z_for_gap(0.8 * critical));
    r.gripper.set_magnet(true);
    r.world.step_until(0.5);
    ASSERT_TRUE(r.gripper.held_body()) << "gap " << 0.8 * critical;
    EXPECT_GT(r.disk_top_z(), disk.thickness_m + 0.5 * 0.8 * critical);
  }
  {
    Picking r(Picking::z_for_gap(1.25 * critical));
    r.gripper.set_magnet(true);
    r.world.step_until(0.5);
    EXPECT_FALSE(r.gripper.held_body()) << "gap " << 1.25 * critical;
    EXPECT_NEAR(r.disk_top_z(), disk.thickness_m, r.world.params().contact_surface_layer_m + 1e-4);
    EXPECT_GT(r.gripper.magnet_force_n(), 0.0);
  }
}

TEST(Gripper, SwitchedOffMagnetExertsNoForceAndLeavesTheDisk) {
  Picking r(Picking::z_for_gap(0.001));
  // Resting on the ground the disk sinks by at most ODE's contact surface layer.
  const double rest_tolerance_m = r.world.params().contact_surface_layer_m + 1e-4;
  r.world.step_until(0.3);
  EXPECT_EQ(r.gripper.magnet_force_n(), 0.0);
  EXPECT_NEAR(r.disk_top_z(), r.disks.body_params().thickness_m, rest_tolerance_m);
  r.move_vertically(-0.1, 0.3);  // pressed onto it, then away again
  r.move_vertically(0.5, 1.0);
  r.world.step_until(r.world.time_s() + 0.5);
  EXPECT_FALSE(r.gripper.held_body());
  EXPECT_NEAR(r.disk_top_z(), r.disks.body_params().thickness_m, 1e-3);
}

TEST(Gripper, HoldLoadedBeyondTheHoldForceLetsGo) {
  GripperParams weak = gripper_params();
  weak.magnet_hold_force_n = 3.0;  // below the disk's 4.9 N weight
  Picking r(Picking::z_for_gap(0.02), weak);
  r.move_vertically(-0.1, 0.4);
  r.gripper.set_magnet(true);
  r.world.step_until(r.world.time_s() + 0.1);
  ASSERT_TRUE(r.gripper.held_body());
  r.move_vertically(0.5, 1.0);
  r.world.step_until(r.world.time_s() + 1.0);
  EXPECT_FALSE(r.gripper.held_body());
  EXPECT_NEAR(r.disk_top_z(), r.disks.body_params().thickness_m, 2e-3);
}

TEST(Gripper, TruthCarriesTheRodSwitchAndTheSignals) {
  Picking r(Picking::z_for_gap(0.05));
  r.world.step();
  const world::TruthFrame& f = r.world.truth();
  int switches = 0;
  for (const auto& s : f.switches) switches += s.actor == r.gripper.actor();
  EXPECT_EQ(switches, 1);
  bool rod = false;
  for (const auto& s : f.signals) {
    if (s.actor == r.gripper.actor() && std::string(s.name) == "rod_length_m") {
      rod = true;
      EXPECT_DOUBLE_EQ(s.value, r.gripper.rod_length_m());
    }
  }
  EXPECT_TRUE(rod);
}

// A dynamic Matrice 100 that takes off with the gripper and hovers: the rotors
// carry the MAV's and the gripper's weight.
TEST(Gripper, HoverThrustCarriesTheGrippersMass) {
  const auto mp = test::matrice100();
  const GripperParams gp = gripper_params();
  world::World w(test::physics(), 2);
  const double standing = vehicle::Matrice100::standing_height_m(mp) + 0.002;
  vehicle::Matrice100 mav(w, mp, "mav", {0, 0, standing}, 0.0);
  // Standing on the ground the rod is pushed in so the face just clears it.
  const double rod = standing + pivot_p_body_m().z() - 0.001;
  Gripper gripper(w, mav.ode_body(), pivot_p_body_m(), gp, "mav", rod);
  w.step();
  EXPECT_TRUE(gripper.rod_switch_closed());
  auto& fc = mav.flight_controller();
  fc.take_off();
  while (fc.status() != vehicle::FlightStatus::kInAir && w.time_s() < 20.0) w.step();
  vehicle::FlightControllerSetpoint sp;
  sp.horizontal = vehicle::HorizontalMode::kVelocity;
  sp.vertical = vehicle::VerticalMode::kHeight;
  sp.yaw_mode = vehicle::YawMode::kRate;
  sp.z = 3.0;
  const double end = w.time_s() + 10.0;
  double thrust_sum = 0.0;
  int n = 0;
  while (w.time_s() < end) {
    if (w.steps() % 20 == 0) fc.set_setpoint(sp, w.time_s());
    w.step();
    if (w.time_s() > end - 2.0) {
      for (int i = 0; i < 4; ++i) thrust_sum += mav.rotor_thrust_n(i);
      ++n;
    }
  }
  const double g = w.params().gravity_m_s2;
  const double expected = (mp.airframe.mass_kg + gp.mass_total_kg) * g;
  EXPECT_NEAR(thrust_sum / n, expected, 0.005 * expected);
  // Without the gripper it would be 2.2 N less: the test tells the two apart.
  EXPECT_GT(thrust_sum / n, mp.airframe.mass_kg * g + 0.5 * gp.mass_total_kg * g);
  EXPECT_FALSE(gripper.rod_switch_closed());
  EXPECT_NEAR(gripper.rod_length_m(), gp.length_extended_m, 2e-3);
  EXPECT_EQ(w.nan_resets(), 0);
}

// The whole pick with a flying Matrice 100 under its emulated N1: fly over a
// disk, descend with the magnet on until the rod switch closes or the disk is
// held, climb to 3 m with it dangling below: the rotors then carry MAV, gripper
// and disk; switched off, the disk falls and lands.
struct FlyingPick {
  FlyingPick()
      : world(test::physics(), 4),
        mav(world, test::matrice100(), "mav", {0, 0, standing_m() + 0.002}, 0.0),
        disks(world, disk_at(disk_xy)),
        gripper(world, mav.ode_body(), pivot_p_body_m(), gripper_params(), "mav",
                standing_m() + 0.002 + pivot_p_body_m().z() - 0.001) {}
  static double standing_m() { return vehicle::Matrice100::standing_height_m(test::matrice100()); }
  static world::DiskFieldParams disk_at(const Eigen::Vector2d& xy) {
    auto p = Picking::one_disk();
    p.disks[0].p_world_m = {xy.x(), xy.y(), 0.0};
    return p;
  }
  // Flies for `seconds` toward the disk's x, y with `vertical` and `z`; stops early
  // when `done` says so. Setpoints every 20 ms, like the autonomy.
  bool fly(vehicle::VerticalMode vertical, double z, double seconds,
           const std::function<bool()>& done = {}) {
    const double end = world.time_s() + seconds;
    while (world.time_s() < end) {
      if (world.steps() % 20 == 0) {
        vehicle::FlightControllerSetpoint sp;
        sp.horizontal = vehicle::HorizontalMode::kPositionOffset;
        const Eigen::Vector3d p = mav.state().p_world_m;
        sp.x = disk_xy.x() - p.x();
        sp.y = disk_xy.y() - p.y();
        sp.vertical = vertical;
        sp.z = z;
        sp.yaw_mode = vehicle::YawMode::kRate;
        mav.flight_controller().set_setpoint(sp, world.time_s());
      }
      world.step();
      if (done && done()) return true;
    }
    return false;
  }
  double mean_thrust_n(double seconds) {
    double sum = 0.0;
    int n = 0;
    fly(vehicle::VerticalMode::kHeight, 3.0, seconds, [&] {
      for (int i = 0; i < 4; ++i) sum += mav.rotor_thrust_n(i);
      ++n;
      return false;
    });
    return sum / n;
  }

  Eigen::Vector2d disk_xy{1.5, -0.5};
  world::World world;
  vehicle::Matrice100 mav;
  world::Disks disks;
  Gripper gripper;
};

TEST(Gripper, FlyingMavPicksADiskCarriesItsWeightAndDropsIt) {
  FlyingPick f;
  const auto mp = test::matrice100();
  const GripperParams gp = gripper_params();
  const double g = f.world.params().gravity_m_s2;
  auto& fc = f.mav.flight_controller();
  ASSERT_EQ(fc.take_off(), vehicle::CommandResult::kAccepted);
  while (fc.status() != vehicle::FlightStatus::kInAir && f.world.time_s() < 20.0) f.world.step();
  f.fly(vehicle::VerticalMode::kHeight, 1.5, 6.0);
  const Eigen::Vector3d over = f.mav.state().p_world_m;
  ASSERT_LT((over.head<2>() - f.disk_xy).norm(), 0.05);
  f.gripper.set_magnet(true);
  const bool touched = f.fly(vehicle::VerticalMode::kClimbRate, -0.2, 15.0, [&] {
    return f.gripper.rod_switch_closed() || f.gripper.held_body().has_value();
  });
  ASSERT_TRUE(touched);
  f.fly(vehicle::VerticalMode::kHeight, 3.0, 8.0);
  ASSERT_TRUE(f.gripper.held_body());
  EXPECT_EQ(*f.gripper.held_body(), f.disks.body(0));
  // Dangling: the disk's top pressed on the face (held where it met it, so a few
  // millimetres off centre), the rod extended by its weight.
  const Eigen::Vector3d top = f.disks.top_centre_world_m(0);
  const Eigen::Vector3d axis = f.gripper.rod_direction_world();
  const Eigen::Vector3d from_face = top - f.gripper.magnet_face_world_m();
  EXPECT_NEAR(from_face.dot(axis), 0.0, 1e-3);
  EXPECT_LT((from_face - from_face.dot(axis) * axis).norm(), 0.5 * gp.magnet_face_m);
  EXPECT_NEAR(f.gripper.rod_length_m(), gp.length_extended_m, 2e-3);
  EXPECT_GT(-axis.z(), std::cos(0.05)) << "hanging within 3 degrees of the vertical";
  EXPECT_GT(top.z(), 2.0);
  const double with_disk = f.mean_thrust_n(2.0);
  const double expected =
      (mp.airframe.mass_kg + gp.mass_total_kg + f.disks.body_params().mass_kg) * g;
  EXPECT_NEAR(with_disk, expected, 0.01 * expected);
  // Released, it falls and lands where it was lifted.
  f.gripper.set_magnet(false);
  f.fly(vehicle::VerticalMode::kHeight, 3.0, 3.0);
  EXPECT_FALSE(f.gripper.held_body());
  EXPECT_NEAR(f.disks.top_centre_world_m(0).z(), f.disks.body_params().thickness_m, 2e-3);
  EXPECT_LT((f.disks.top_centre_world_m(0).head<2>() - f.disk_xy).norm(), 0.3);
  EXPECT_EQ(f.world.nan_resets(), 0);
}

}  // namespace
}  // namespace rig::payload
