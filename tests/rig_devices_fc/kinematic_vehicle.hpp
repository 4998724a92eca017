#pragma once
// A kinematic stand-in for the aircraft behind the emulated N1, for tests:
// first-order velocity response to setpoints, tasks as simple climbs and
// descents, ground contact at height 0. Not physics; just enough truth to
// check the emulator's logic (and, in tests/dji_integration, the driver).

#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include "rig/devices/flight_controller_vehicle.hpp"

namespace rig::devices::testing {

class KinematicVehicle : public FlightControllerVehicle {
 public:
  double takeoff_height_m = 1.5;     //!< where the take-off task stops climbing
  double task_climb_rate_m_s = 1.5;  //!< take-off climb rate
  double task_sink_rate_m_s = 1.0;   //!< landing descent rate
  double time_constant_s = 0.25;     //!< velocity response
  double gravity_m_s2 = 9.81;

  FcVehicleState s;   //!< the state the emulator reads; tests may edit it (e.g. RC)
  int brakes = 0;     //!< brake_and_hover calls
  int setpoints = 0;  //!< set_setpoint calls
  std::optional<FcSetpoint> last_setpoint;
  std::optional<FcTask> task;

  FcVehicleState state() const override { return s; }
  void set_motors(bool on) override { s.motors_on = on; }
  void start_task(FcTask t) override {
    task = t;
    if (t == FcTask::take_off) s.motors_on = true;
    last_setpoint.reset();
  }
  void set_setpoint(const FcSetpoint& sp) override {
    ++setpoints;
    last_setpoint = sp;
    task.reset();
  }
  void brake_and_hover() override {
    ++brakes;
    FcSetpoint hover;
    hover.horizontal = FcSetpoint::Horizontal::velocity;
    hover.vertical = FcSetpoint::Vertical::velocity;
    hover.yaw_mode = FcSetpoint::Yaw::rate;
    last_setpoint = hover;
    if (task != FcTask::land) task.reset();
  }

  //! Advances the kinematics by dt.
  void step(double dt) {
    Eigen::Vector3d v_cmd = Eigen::Vector3d::Zero();  // NED
    double yaw_rate = 0;
    if (task == FcTask::take_off) {
      v_cmd.z() = s.height_above_takeoff_m < takeoff_height_m ? -task_climb_rate_m_s : 0.0;
      if (s.height_above_takeoff_m >= takeoff_height_m) {
        task.reset();
        s.takeoff_task_done = true;
      }
    } else if (task == FcTask::land || task == FcTask::go_home) {
      v_cmd.z() = task_sink_rate_m_s;
    } else if (last_setpoint && s.motors_on) {
      v_cmd = command_velocity(*last_setpoint);
      if (last_setpoint->yaw_mode == FcSetpoint::Yaw::rate) yaw_rate = last_setpoint->yaw;
    }
    if (!s.motors_on) v_cmd = Eigen::Vector3d(0, 0, s.on_ground ? 0.0 : task_sink_rate_m_s);
    const double k = dt / (time_constant_s + dt);
    const Eigen::Vector3d v_new = s.v_ground_m_s + k * (v_cmd - s.v_ground_m_s);
    s.a_ground_m_s2 = (v_new - s.v_ground_m_s) / dt;
    s.v_ground_m_s = v_new;
    s.height_above_takeoff_m -= s.v_ground_m_s.z() * dt;
    s.altitude_m = s.height_above_takeoff_m;
    if (s.height_above_takeoff_m <= 0.0) {
      s.height_above_takeoff_m = 0.0;
      s.v_ground_m_s.z() = std::min(0.0, s.v_ground_m_s.z());
      s.on_ground = true;
      if (task == FcTask::land || task == FcTask::go_home) task.reset();
    } else if (s.height_above_takeoff_m > 0.05) {
      s.on_ground = false;
    }
    const double north_m_per_rad = 6378137.0;
    s.latitude_rad += s.v_ground_m_s.x() * dt / north_m_per_rad;
    s.longitude_rad += s.v_ground_m_s.y() * dt / north_m_per_rad;
    s.w_body_rad_s = Eigen::Vector3d(0, 0, yaw_rate);
    s.q_ground_body =
        (s.q_ground_body * Eigen::AngleAxisd(yaw_rate * dt, Eigen::Vector3d::UnitZ())).normalized();
  }

 private:
  Eigen::Vector3d command_velocity(const FcSetpoint& sp) const {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    if (sp.horizontal == FcSetpoint::Horizontal::velocity) {
      v.head<2>() = sp.xy;
    } else if (sp.horizontal == FcSetpoint::Horizontal::tilt) {
      // Small-angle steady state of a drag-free quad: tilt maps to acceleration;
      // here to a velocity proportional to it, enough for a stand-in.
      v.x() = -std::tan(sp.xy.y()) * gravity_m_s2;  // pitch forward (negative) -> north
      v.y() = std::tan(sp.xy.x()) * gravity_m_s2;
    }
    if (sp.vertical == FcSetpoint::Vertical::velocity) v.z() = -sp.z;
    if (sp.vertical == FcSetpoint::Vertical::height) v.z() = -(sp.z - s.height_above_takeoff_m);
    return v;
  }
};

}  // namespace rig::devices::testing
