#pragma once
// A world with one Matrice 100 standing on the ground, and helpers that fly it
// with 50 Hz setpoints like the autonomy does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>

#include "rig/vehicle/matrice100.hpp"

namespace rig::vehicle::test {

inline std::string models_dir() {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  return std::string(source ? source : ".") + "/models";
}

//! Height of the centre of mass above the ground when the feet touch it [m].
inline double standing_height_m(const Matrice100Params& p) {
  return -(p.feet.positions_body_m[0].z() - 0.5 * p.feet.pad_box_m.z());
}

struct Flight {
  explicit Flight(std::uint64_t seed = 1,
                  world::WorldParams wp = world::WorldParams::load_default(models_dir()),
                  Matrice100Params mp = Matrice100Params::load_default(models_dir()))
      : world_params(wp),
        params(mp),
        world(std::make_unique<world::World>(wp, seed)),
        mav(std::make_unique<Matrice100>(
            *world, mp, "mav", Eigen::Vector3d(0, 0, standing_height_m(mp) + 0.002), 0.0)) {}

  // Any non-finite state during a test is a failure (the world counts and survives it).
  ~Flight() { EXPECT_EQ(world->nan_resets(), 0); }
  Flight(const Flight&) = delete;
  Flight& operator=(const Flight&) = delete;

  //! Steps `seconds`, sending `sp` every 20 ms (none when `send` is false), calling
  //! `each` after every physics step.
  void fly(const FlightControllerSetpoint& sp, double seconds, bool send = true,
           const std::function<void()>& each = {}) {
    const double end = world->time_s() + seconds;
    while (world->time_s() < end - 1e-9) {
      if (send && world->steps() % 20 == 0)
        mav->flight_controller().set_setpoint(sp, world->time_s());
      world->step();
      if (each) each();
    }
  }
  //! Takes off and climbs to `height_m` above home with height setpoints.
  void hover_at(double height_m) {
    mav->flight_controller().take_off();
    while (mav->flight_controller().status() != FlightStatus::kInAir && world->time_s() < 20.0) {
      world->step();
    }
    fly(height_setpoint(height_m), 3.0 + height_m / 2.0);
  }
  static FlightControllerSetpoint height_setpoint(double height_m) {
    FlightControllerSetpoint sp;
    sp.horizontal = HorizontalMode::kVelocity;
    sp.vertical = VerticalMode::kHeight;
    sp.yaw_mode = YawMode::kRate;
    sp.z = height_m;
    return sp;
  }
  VehicleState state() const { return mav->state(); }

  world::WorldParams world_params;
  Matrice100Params params;
  std::unique_ptr<world::World> world;
  std::unique_ptr<Matrice100> mav;
};

//! ZYX Euler angles (roll, pitch, yaw) of a world-from-body rotation [rad].
inline Eigen::Vector3d euler_rpy(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return {std::atan2(r(2, 1), r(2, 2)), std::asin(-std::clamp(r(2, 0), -1.0, 1.0)),
          std::atan2(r(1, 0), r(0, 0))};
}

}  // namespace rig::vehicle::test
