#pragma once
// Every number of the Matrice 100 model, loaded from models/vehicles/matrice100.yaml.

#include <Eigen/Core>
#include <array>
#include <string>

#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::vehicle {

//! Rigid body and aerodynamics.
struct AirframeParams {
  double mass_kg = 0.0;                                     //!< take-off mass [kg]
  double max_takeoff_mass_kg = 0.0;                         //!< limit [kg]
  double wheelbase_m = 0.0;                                 //!< motor-to-motor diagonal [m]
  Eigen::Vector3d inertia_kg_m2 = Eigen::Vector3d::Zero();  //!< principal moments [kg m^2]
  Eigen::Vector3d body_box_m = Eigen::Vector3d::Zero();     //!< collision box [m]
  Eigen::Vector3d drag_area_m2 = Eigen::Vector3d::Zero();   //!< CdA per body axis [m^2]
  double frame_friction_mu = 0.0;                           //!< friction of the frame box
};

//! Rotors and motors.
struct RotorParams {
  std::array<double, 4> arm_angles_rad{};   //!< arm directions from body x [rad]
  std::array<double, 4> spin_directions{};  //!< +1: spins about body +z
  double height_m = 0.0;                    //!< rotor plane above the centre of mass [m]
  double thrust_coefficient = 0.0;          //!< k in T = k w^2 [N s^2/rad^2]
  double torque_coefficient = 0.0;          //!< q in Q = q w^2 [N m s^2/rad^2]
  double omega_max_rad_s = 0.0;             //!< saturation [rad/s]
  double omega_idle_rad_s = 0.0;            //!< idle with motors on [rad/s]
  double time_constant_s = 0.0;             //!< first-order motor lag [s]
  double efficiency = 0.0;                  //!< shaft / electrical power
};

//! Battery pack.
struct BatteryParams {
  double capacity_wh = 0.0;       //!< energy [W h]
  double usable_fraction = 0.0;   //!< usable share of it
  double voltage_full_v = 0.0;    //!< at full charge [V]
  double voltage_empty_v = 0.0;   //!< when empty [V]
  double avionics_power_w = 0.0;  //!< constant draw [W]
};

//! Landing feet, switches and magnets.
struct FeetParams {
  std::array<Eigen::Vector3d, 4> positions_body_m{};    //!< pad centres [m, body]
  Eigen::Vector3d pad_box_m = Eigen::Vector3d::Zero();  //!< pad extent [m]
  double friction_mu = 0.0;                             //!< pad friction
  std::array<Eigen::Vector2d, 2> switch_offsets_m{};    //!< switches in the pad's bottom face [m]
  double switch_travel_m = 0.0;                         //!< closing distance [m]
  double magnet_force_total_n = 0.0;                    //!< rated force of all four [N]
  double magnet_range_m = 0.0;                          //!< gap of zero force [m]
};

//! The emulated N1 inner loop.
struct FlightControllerParams {
  double control_rate_hz = 0.0;               //!< loop rate [Hz]
  double attitude_time_constant_s = 0.0;      //!< tilt response tau [s]
  double attitude_gain = 0.0;                 //!< tilt response static gain
  double attitude_tracking_gain_1_s = 0.0;    //!< rate per attitude error [1/s]
  double rate_tracking_gain_1_s = 0.0;        //!< acceleration per rate error [1/s]
  double tilt_max_rad = 0.0;                  //!< roll and pitch limit [rad]
  double climb_rate_max_m_s = 0.0;            //!< ascent limit [m/s]
  double descent_rate_max_m_s = 0.0;          //!< descent limit [m/s]
  double yaw_rate_max_rad_s = 0.0;            //!< yaw rate limit [rad/s]
  double yaw_rate_time_constant_s = 0.0;      //!< yaw rate response tau [s]
  double yaw_acceleration_max_rad_s2 = 0.0;   //!< yaw rate reference slew [rad/s^2]
  double yaw_angle_gain_1_s = 0.0;            //!< yaw rate per yaw error [1/s]
  double horizontal_speed_max_m_s = 0.0;      //!< speed limit [m/s]
  double velocity_gain_1_s = 0.0;             //!< acceleration per velocity error [1/s]
  double velocity_integral_gain_1_s2 = 0.0;   //!< velocity integrator [1/s^2]
  double velocity_integral_limit_m_s2 = 0.0;  //!< its bound [m/s^2]
  double position_gain_1_s = 0.0;             //!< velocity per position error [1/s]
  double climb_gain_1_s = 0.0;                //!< vertical acceleration per climb error [1/s]
  double climb_integral_gain_1_s2 = 0.0;      //!< integral gain [1/s^2]
  double climb_integral_band_m_s = 0.0;       //!< integrate only within this error [m/s]
  double climb_integral_limit_m_s2 = 0.0;     //!< integrator bound [m/s^2]
  double height_gain_1_s = 0.0;               //!< climb rate per height error [1/s]
  double setpoint_timeout_s = 0.0;            //!< failsafe hover after [s]
  double takeoff_height_m = 0.0;              //!< auto take-off height [m]
  double takeoff_climb_rate_m_s = 0.0;        //!< auto take-off climb [m/s]
  double landing_descent_rate_m_s = 0.0;      //!< auto landing descent [m/s]
  double touchdown_speed_m_s = 0.0;           //!< touchdown detection speed [m/s]
  double touchdown_time_s = 0.0;              //!< ... held this long [s]
  double ground_detect_descent_m_s = 0.0;     //!< SDK descent command that detects ground [m/s]
  double ground_detect_time_s = 0.0;          //!< ... not descending for this long [s]
  double ground_detect_speed_m_s =
      0.0;  //!< ... "not descending": slower than this, estimated [m/s]
  double finishing_landing_time_s = 0.0;  //!< spin-down time [s]
  double go_home_height_m = 0.0;          //!< go-home minimum height [m]
  double go_home_speed_m_s = 0.0;         //!< go-home speed [m/s]
  double go_home_arrival_radius_m = 0.0;  //!< landing starts within [m]
  double task_height_tolerance_m = 0.0;   //!< take-off/go-home climb done within [m]
  double min_thrust_tilt_cos = 0.0;       //!< floor of cos(tilt) in thrust compensation
  double in_air_height_m = 0.0;           //!< counts as in the air above [m]
};

//! The whole vehicle file.
struct Matrice100Params {
  AirframeParams airframe;                   //!< body
  RotorParams rotors;                        //!< rotors
  BatteryParams battery;                     //!< battery
  FeetParams feet;                           //!< feet, switches, magnets
  FlightControllerParams flight_controller;  //!< N1
  double gravity_m_s2 = 9.80665;             //!< filled from the world by Matrice100

  //! Reads a vehicle file root.
  static Matrice100Params load(const firmware_bridge::params::ParameterNode& root);
  //! Loads `models/vehicles/matrice100.yaml` below `models_dir`.
  static Matrice100Params load_default(const std::string& models_dir);
};

}  // namespace rig::vehicle
