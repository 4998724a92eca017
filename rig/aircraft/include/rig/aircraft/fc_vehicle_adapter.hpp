#pragma once
// Binds the wire-level N1 emulator (rig/devices) to the ODE Matrice 100 and its
// physical N1 inner loop (rig/vehicle). The emulator speaks DJI's frames
// (NED/FRD, the broadcast's units); the vehicle speaks the field frame
// (FLU, SI). This adapter is the only place where the two meet, and all frame
// changes go through firmware_bridge::field_frame, which the autonomy's driver
// uses too.
//
// The state it reports is the flight controller's fused estimate: the truth
// with ideal sensors (as DJI's own simulator reports it), or with realistic
// sensors (use_realistic_sensors) the outcome model of rig/sensors: position =
// truth + GNSS error, height above take-off = barometric with its drift and
// ground effect, velocity and attitude with small correlated errors, GPS health
// from the satellites. Angular rate and acceleration stay truth-derived.
// With realistic sensors the N1's own loops (height, velocity and position hold,
// attitude) fly on that same estimate, as on the aircraft: the adapter attaches
// it to the vehicle (Matrice100::set_state_estimate) as the estimate's errors
// applied to the truth of each control step. The gyro rates stay truth.
//
// "On the ground" is the N1's own landing detection (the vehicle's inner loop:
// standby, or a landing it detected), never the foot switches, which only the
// onboard computer reads.
//
// The N1's magnetometer (use_magnetometer) runs in either mode: its field goes
// into the broadcast's item 6 and its disturbance flag is what the emulator's
// compass failsafe debounces (a disturbance field is the compass_failsafe fault).

#include <memory>

#include "firmware_bridge/field_frame/field_frame.hpp"
#include "rig/devices/flight_controller_vehicle.hpp"
#include "rig/sensors/magnetometer.hpp"
#include "rig/sensors/navigation_sensors.hpp"
#include "rig/vehicle/matrice100.hpp"

namespace rig::aircraft {

class FcVehicleAdapter : public devices::FlightControllerVehicle {
 public:
  //! `mav` must outlive the adapter. `t_s` is the simulated time at creation.
  FcVehicleAdapter(vehicle::Matrice100& mav, const firmware_bridge::field_frame::FieldFrame& field,
                   double t_s);
  ~FcVehicleAdapter();
  FcVehicleAdapter(const FcVehicleAdapter&) = delete;
  FcVehicleAdapter& operator=(const FcVehicleAdapter&) = delete;

  //! Call after every physics step: tracks time and the acceleration estimate.
  void update(double t_s);
  //! The pilot's RC mode switch (scenario state).
  void set_rc_mode(devices::RcMode mode) { rc_mode_ = mode; }
  //! Reports the N1's estimate from the sensor error models from now on.
  //! `atmosphere` is the arena's common GNSS error and must outlive the adapter.
  void use_realistic_sensors(const sensors::NavigationSensorParams& params,
                             sensors::GnssAtmosphericError& atmosphere, std::uint64_t seed);
  //! The sensors behind the estimate (their fault hooks); null with ideal sensors.
  sensors::NavigationSensors* navigation() { return navigation_.get(); }
  //! Models the N1's magnetometer from now on (stepped with update()).
  void use_magnetometer(const sensors::MagnetometerParams& params, std::uint64_t seed);
  //! The magnetometer (its disturbance hook); null if not modelled.
  sensors::MagnetometerModel* magnetometer() { return magnetometer_.get(); }
  //! Its last sample (zero field, no disturbance if not modelled).
  const sensors::MagnetometerSample& magnetometer_sample() const { return magnetometer_sample_; }

  //! The state the N1's loops fly on for a true state: the truth plus the fused
  //! estimate's current errors (the truth itself with ideal sensors).
  vehicle::VehicleState estimated(const vehicle::VehicleState& truth) const;

  devices::FcVehicleState state() const override;
  void set_motors(bool on) override;
  void start_task(devices::FcTask task) override;
  void set_setpoint(const devices::FcSetpoint& setpoint) override;
  void brake_and_hover() override;

  //! The setpoint as the vehicle receives it (for tests and the recording).
  static vehicle::FlightControllerSetpoint to_vehicle(
      const devices::FcSetpoint& sp, const firmware_bridge::field_frame::FieldFrame& field,
      double max_total_thrust_n);

 private:
  // The fused estimate's errors against the truth it was made from, in the field
  // frame: what the N1 believes minus what is.
  struct EstimateError {
    Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();  // z: barometric height error
    Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q_world = Eigen::Quaterniond::Identity();  // left error rotation
  };

  void step_navigation(double t_s);
  void latch_takeoff_reference_if_motors_off();

  vehicle::Matrice100& mav_;
  const firmware_bridge::field_frame::FieldFrame& field_;
  double t_s_;
  double takeoff_z_m_;
  Eigen::Vector3d v_prev_world_m_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_world_m_s2_ = Eigen::Vector3d::Zero();
  devices::RcMode rc_mode_ = devices::RcMode::f;
  std::unique_ptr<sensors::NavigationSensors> navigation_;
  std::unique_ptr<sensors::MagnetometerModel> magnetometer_;
  sensors::MagnetometerSample magnetometer_sample_{};
  EstimateError estimate_error_;
};

}  // namespace rig::aircraft
