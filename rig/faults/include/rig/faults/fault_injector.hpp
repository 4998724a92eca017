#pragma once
// Applies a fault schedule where the faults act: the caller registers the
// fault hooks of its run (serial links, the N1 emulator, sensor models, switch
// banks, the payload node, the vehicles, the wind) under their device names,
// then calls step() once per physics step. On every start or end event the
// device's hooks are recomputed from all the faults active on it, so
// overlapping faults combine (losses compound, latencies add, scales multiply,
// offsets add); a wind gust is re-evaluated every step while it acts.
//
//   FaultInjector injector(FaultSchedule::load(scenario));
//   injector.add_serial("mav1/fc", fc_link);
//   injector.add_magnetometer("mav1/fc", magnetometer);
//   ...
//   for each step: injector.step(t_s, heights);

#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "firmware_bridge/transport/virtual_serial_device.hpp"
#include "rig/devices/flight_controller_emulator.hpp"
#include "rig/devices/payload_node_emulator.hpp"
#include "rig/devices/radio_relay.hpp"
#include "rig/faults/fault_schedule.hpp"
#include "rig/payload/gripper.hpp"
#include "rig/sensors/barometer.hpp"
#include "rig/sensors/contact_switch.hpp"
#include "rig/sensors/gnss_error.hpp"
#include "rig/sensors/lidar_lite.hpp"
#include "rig/sensors/magnetometer.hpp"
#include "rig/vehicle/matrice100.hpp"
#include "rig/world/wind.hpp"

namespace rig::faults {

//! One camera of a MAV as camera_disconnect sees it: its name on the MAV and
//! the switch that takes it off the bus (true) or plugs it back in (false).
struct CameraHook {
  std::string name{};                       //!< the autonomy's name for it, e.g. "bottom"
  std::function<void(bool gone)> set_gone;  //!< called on every change only
};

//! The 1-cos gust profile: 0 at the start, `peak` after `rise_time_s`, held.
Eigen::Vector3d gust_profile_m_s(const Eigen::Vector3d& peak, double rise_time_s,
                                 double since_start_s);

//! The fault hooks of one MAV in `rig run`; null members are not emulated.
struct MavFaultTargets {
  std::string id{};                                    //!< vehicle id
  vehicle::Matrice100* body = nullptr;                 //!< motors, foot magnets
  sensors::MagnetometerModel* magnetometer = nullptr;  //!< the N1's (compass failsafe)
  firmware_bridge::transport::VirtualSerialDevice* fc_link = nullptr;    //!< id/fc serial
  firmware_bridge::transport::VirtualSerialDevice* feet_link = nullptr;  //!< id/feet serial
  sensors::ContactSwitchBank* foot_switches = nullptr;                   //!< eight foot switches
  sensors::GnssReceiverModel* gnss = nullptr;                            //!< id/gnss
  sensors::BarometerModel* baro = nullptr;                               //!< id/baro
};

class FaultInjector {
 public:
  explicit FaultInjector(FaultSchedule schedule);
  //! Registers every hook of one MAV under its device names.
  void add_mav(const MavFaultTargets& t);

  // Targets; each must outlive the injector. `device` is the schedule's name.
  void add_serial(const std::string& device, firmware_bridge::transport::VirtualSerialDevice& link);
  //! The N1's magnetometer ("mav1/fc"): compass_failsafe is a disturbance field on it.
  void add_magnetometer(const std::string& device, sensors::MagnetometerModel& magnetometer);
  void add_gnss_receiver(const std::string& device, sensors::GnssReceiverModel& receiver);
  void add_gnss_atmosphere(sensors::GnssAtmosphericError& atmosphere);
  void add_barometer(const std::string& device, sensors::BarometerModel& barometer);
  //! Foot switches ("mav1/feet") or the rod switch ("mav1/gripper", switch 0).
  void add_switches(const std::string& device, sensors::ContactSwitchBank& bank, int count);
  void add_lidar(const std::string& device, sensors::LidarLiteModel& lidar);
  void add_payload_node(const std::string& device, devices::PayloadNodeEmulator& node);
  //! The gripper's electromagnet ("mav1/gripper"): weak_magnet scales its pull and hold.
  void add_gripper(const std::string& device, payload::Gripper& gripper);
  //! The vehicle `id`: "id/motors" (motor failure) and "id/feet" (weak foot magnets).
  void add_vehicle(const std::string& id, vehicle::Matrice100& mav);
  void add_wind(world::WindModel& wind);
  //! The cameras of one MAV ("id/cameras"). Throws firmware_bridge::params::ParameterError
  //! (file, line, key) for a camera_disconnect on that device naming a camera not among them.
  void add_cameras(const std::string& device, std::vector<CameraHook> cameras);
  //! The radio relay: "<id>/radio" for each MAV node in `mav_nodes`, "world/radio"
  //! (every link) and, if `basestation_node` is not empty, "world/basestation_radio".
  void add_radio(devices::RadioRelay& relay, const std::vector<std::string>& mav_nodes,
                 const std::string& basestation_node);

  //! A fault asked for while the run goes on (the live view's rig.inject_fault):
  //! `entry_text` is one entry of a scenario's `faults:` list (JSON, or YAML),
  //! validated exactly as the scenario's are, `origin` standing for the file in
  //! messages; without `at_s` or `when` it starts at `now_s`. Its device must be
  //! in this run (and a camera_disconnect's camera on that MAV). Throws
  //! firmware_bridge::params::ParameterError saying what is wrong; returns its index.
  std::size_t inject(const std::string& entry_text, const std::string& origin,
                     const scenario::Scenario& scenario, double now_s);

  //! Faults with no registered target for their kind (device not in this run).
  std::vector<const Fault*> unbound() const;
  //! Evaluates the schedule at `t_s`, applies what changed; returns this step's events.
  const std::vector<FaultEvent>& step(double t_s, std::span<const VehicleHeight> heights);

  FaultSchedule& schedule() { return schedule_; }
  const FaultSchedule& schedule() const { return schedule_; }

 private:
  bool bound(const Fault& f) const;
  void apply(const std::string& device, double t_s);
  void apply_cameras(const std::string& device, const std::vector<std::size_t>& active);
  std::vector<std::size_t> active_on(const std::string& device) const;

  FaultSchedule schedule_;
  std::map<std::string, firmware_bridge::transport::VirtualSerialDevice*> serial_;
  std::map<std::string, sensors::MagnetometerModel*> magnetometers_;
  std::map<std::string, sensors::GnssReceiverModel*> gnss_;
  sensors::GnssAtmosphericError* atmosphere_ = nullptr;
  std::map<std::string, sensors::BarometerModel*> baro_;
  std::map<std::string, std::pair<sensors::ContactSwitchBank*, int>> switches_;
  std::map<std::string, sensors::LidarLiteModel*> lidar_;
  std::map<std::string, devices::PayloadNodeEmulator*> payload_;
  std::map<std::string, payload::Gripper*> grippers_;
  std::map<std::string, vehicle::Matrice100*> vehicles_;  // by vehicle id
  world::WindModel* wind_ = nullptr;
  devices::RadioRelay* radio_ = nullptr;
  std::map<std::string, std::string> radio_nodes_;  // device -> relay node ("" = every link)
  bool gust_active_ = false;
  struct BoundCamera {
    CameraHook hook;
    bool gone = false;
  };
  std::map<std::string, std::vector<BoundCamera>> cameras_;  // by device "id/cameras"
};

}  // namespace rig::faults
