// The emulated N1 flies on its own fused estimate, as the aircraft does: with
// realistic sensors its height and position hold keep the *estimate* at the
// setpoint, so an error in the barometer or the GNSS solution moves the real
// aircraft by that error (and the broadcast, which carries the estimate, does
// not show it). Checked on the ODE truth against the injected error's size.
#include <gtest/gtest.h>

#include <cmath>

#include "../rig_vehicle/flight_fixture.hpp"
#include "fault_test_support.hpp"
#include "rig/aircraft/fc_vehicle_adapter.hpp"

namespace rig::aircraft {
namespace {

using vehicle::FlightControllerSetpoint;
using vehicle::test::Flight;

struct EstimatedFlight {
  Flight flight;
  firmware_bridge::field_frame::FieldFrame field{{24.4, 54.6, 10.0}, 0.3};
  sensors::NavigationSensorParams params =
      sensors::NavigationSensorParams::load(faults::test::source_dir() / "models/sensors");
  sensors::GnssAtmosphericError atmosphere{params.atmosphere, 3};
  FcVehicleAdapter adapter{*flight.mav, field, 0.0};

  explicit EstimatedFlight(bool realistic) {
    if (realistic) adapter.use_realistic_sensors(params, atmosphere, 9);
  }

  // Takes off through the adapter (as the emulator does) and flies `sp` at 50 Hz.
  void take_off_and_fly(const FlightControllerSetpoint& sp, double seconds) {
    adapter.start_task(devices::FcTask::take_off);
    const auto each = [&] { adapter.update(flight.world->time_s()); };
    while (flight.mav->flight_controller().status() != vehicle::FlightStatus::kInAir &&
           flight.world->time_s() < 20.0) {
      flight.world->step();
      each();
    }
    flight.fly(sp, seconds, true, each);
  }
  //! Flies on: `sp` at 50 Hz, or none (the N1's hold of where it was) when `send` is false.
  void fly(const FlightControllerSetpoint& sp, double seconds, bool send = true) {
    flight.fly(sp, seconds, send, [&] { adapter.update(flight.world->time_s()); });
  }
  double true_height_m() const { return flight.state().p_world_m.z() - start_z_m; }
  double estimated_height_m() const { return adapter.state().height_above_takeoff_m; }

  double start_z_m = flight.state().p_world_m.z();
};

FlightControllerSetpoint hold(double height_m) {
  FlightControllerSetpoint sp = Flight::height_setpoint(height_m);
  sp.horizontal = vehicle::HorizontalMode::kPositionOffset;  // (0, 0): hold here
  return sp;
}

TEST(N1Estimate, WithIdealSensorsTheN1HoldsTheTrueHeight) {
  EstimatedFlight f(false);
  f.take_off_and_fly(hold(5.0), 15.0);
  EXPECT_NEAR(f.true_height_m(), 5.0, 0.1);
}

TEST(N1Estimate, ABarometerReadingHighMakesTheN1HoldTheAircraftLowByTheError) {
  EstimatedFlight nominal(true);
  EstimatedFlight drifting(true);
  nominal.take_off_and_fly(hold(6.0), 5.0);
  drifting.take_off_and_fly(hold(6.0), 5.0);
  // 0.1 m/s for 15 s: the barometer reads 1.5 m high at the end.
  drifting.adapter.navigation()->barometer().set_drift_rate_m_s(0.1);
  nominal.fly(hold(6.0), 15.0);
  drifting.fly(hold(6.0), 15.0);
  drifting.adapter.navigation()->barometer().set_drift_rate_m_s(0.0);
  nominal.fly(hold(6.0), 3.0);
  drifting.fly(hold(6.0), 3.0);
  // Both estimates sit at the setpoint; the real heights differ by the drift.
  EXPECT_NEAR(nominal.estimated_height_m(), 6.0, 0.15);
  EXPECT_NEAR(drifting.estimated_height_m(), 6.0, 0.15);
  EXPECT_NEAR(nominal.true_height_m() - drifting.true_height_m(), 1.5, 0.15);
}

TEST(N1Estimate, AGnssJumpMakesTheN1MoveTheAircraftAgainstTheOffset) {
  EstimatedFlight nominal(true);
  EstimatedFlight jumped(true);
  nominal.take_off_and_fly(hold(5.0), 5.0);
  jumped.take_off_and_fly(hold(5.0), 5.0);
  nominal.fly(hold(5.0), 2.0, false);
  jumped.fly(hold(5.0), 2.0, false);
  // The solution jumps 3 m north, 2 m east: the N1 believes it moved and flies back.
  jumped.adapter.navigation()->receiver().set_offset_ned_m({3.0, 2.0, 0.0});
  // No setpoints: the N1 holds the position it was at (its failsafe hover), by its estimate.
  nominal.fly(hold(5.0), 15.0, false);
  jumped.fly(hold(5.0), 15.0, false);
  const Eigen::Vector3d d_world_m =
      jumped.flight.state().p_world_m - nominal.flight.state().p_world_m;
  const Eigen::Vector3d d_ned_m = jumped.field.ned_from_field(d_world_m);
  EXPECT_NEAR(d_ned_m.x(), -3.0, 0.3);
  EXPECT_NEAR(d_ned_m.y(), -2.0, 0.3);
}

}  // namespace
}  // namespace rig::aircraft
