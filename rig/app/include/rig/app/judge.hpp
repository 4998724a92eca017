#pragma once
// Scoring a run. The judge sees the run as data: each physics step a sample of
// every MAV's truth (observe), each period the sample and the processes'
// states (verdict); it ends the run with a verdict or lets it go on. It never
// reads the world itself, so a judge is tested on synthetic samples.
//
//   LandingJudge  landed on the moving platform (exit 0), on the ground
//                 (aborted), crashed, or timeout. models/judges/landing.yaml.
//   SurvivalJudge a run without a goal (benches): completed at the time limit
//                 when nothing crashed. models/judges/survival.yaml.
//   TreasureHuntJudge  Challenge 3 points for the disks at rest in the drop box or
//                 zone, picks, drops, ceiling; treasure_hunt_judge.hpp.
//
// Both end a run as crashed when a MAV tilts beyond the limit once airborne or
// an autonomy or the base station exits with an error.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rig/supervisor/child_process.hpp"

namespace rig::app {

//! One MAV's truth at a time.
struct MavSample {
  std::string id{};
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
  int closed_foot_switches = 0;  //!< contacts (truth, not the switch outputs)
  bool motors_on = false;
  bool in_air = false;     //!< the vehicle's flight status
  bool magnet_on = false;  //!< picking MAV: the gripper's magnet is energised (truth)
  //! Contacts begun so far between the airframe (frame, feet) and anything but the
  //! ground: the drop box, a base, a disk, another MAV [count].
  int collisions = 0;
};

//! One treasure-hunt disk's truth at a time.
struct DiskSample {
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();    //!< its centre [m]
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();  //!< [m/s]
  int held_by = -1;  //!< index of the MAV whose gripper holds it; -1: none
};

struct RunSample {
  double t_s = 0;
  std::vector<MavSample> mavs{};  //!< scenario order
  //! Top centre of the landing platform, if the scenario has the vehicle [m].
  std::optional<Eigen::Vector3d> platform_top_world_m{};
  std::vector<DiskSample> disks{};  //!< the treasure hunt's disks, in the arena's order
};

//! The processes of a run, as the supervisor last saw them.
struct ProcessStates {
  std::vector<std::optional<supervisor::ExitStatus>> autonomy{};  //!< per MAV; none: running
  std::vector<std::string> mission_state{};                       //!< per MAV, from the downlink
  std::optional<supervisor::ExitStatus> basestation{};            //!< none: running or absent
};

struct Verdict {
  std::string outcome{};  //!< landed, completed, aborted, crashed, timeout
  std::string detail{};   //!< a sentence a person can read
  bool success = false;   //!< the scenario's goal was met (exit code 0)
  std::optional<double> t_landed_s{};
  std::optional<double> t_touchdown_s{};
  std::optional<double> touchdown_offset_m{};
};

class Judge {
 public:
  virtual ~Judge() = default;
  //! Every physics step.
  virtual void observe(const RunSample& sample) = 0;
  //! Every period: a verdict ends the run.
  virtual std::optional<Verdict> verdict(const RunSample& sample, const ProcessStates& p) = 0;
  //! Largest tilt of any MAV once airborne so far [deg].
  virtual double max_tilt_deg() const = 0;
  //! The judge's own score for result.json (null: none beyond the verdict).
  virtual nlohmann::json report() const { return nullptr; }
};

//! The flight of each MAV as the judges need it: airborne yet, largest tilt.
class FlightLog {
 public:
  void observe(const RunSample& sample);
  bool ever_airborne(std::size_t mav) const { return mav < airborne_.size() && airborne_[mav]; }
  double max_tilt_deg(std::size_t mav) const { return mav < tilt_.size() ? tilt_[mav] : 0.0; }
  double max_tilt_deg() const;

 private:
  std::vector<bool> airborne_;
  std::vector<double> tilt_;
};

//! Tilt of the body's up axis from the vertical [deg].
double tilt_deg(const Eigen::Quaterniond& q_world_body);

//! What ends any run before its goal: MAV `i` toppled beyond `crash_tilt_deg` once
//! airborne, or its autonomy exited with an error.
std::optional<Verdict> crash_of(std::size_t i, const RunSample& s, const ProcessStates& p,
                                const FlightLog& flights, double crash_tilt_deg);
//! The base station exited with an error.
std::optional<Verdict> basestation_crash(const ProcessStates& p);

struct LandingJudgeParams {
  double crash_tilt_deg = 70.0;
  int touchdown_min_closed_switches = 2;
  int landed_min_closed_switches = 4;
  double platform_height_tolerance_m = 0.1;
  //! Throws firmware_bridge::params::ParameterError naming file and line.
  static LandingJudgeParams load_file(const std::filesystem::path& file);
};

class LandingJudge final : public Judge {
 public:
  //! `platform_radius_m`: how far from the platform's centre the body may be and be on it.
  LandingJudge(LandingJudgeParams params, double platform_radius_m, double time_limit_s);
  void observe(const RunSample& sample) override { flights_.observe(sample); }
  std::optional<Verdict> verdict(const RunSample& sample, const ProcessStates& p) override;
  double max_tilt_deg() const override { return flights_.max_tilt_deg(); }

 private:
  bool on_platform(const MavSample& m, const RunSample& s) const;
  std::optional<Verdict> landing_of(std::size_t i, const RunSample& s, const ProcessStates& p);

  LandingJudgeParams params_;
  double platform_radius_m_;
  double time_limit_s_;
  FlightLog flights_;
  std::vector<std::optional<double>> t_touchdown_s_;
};

class SurvivalJudge final : public Judge {
 public:
  SurvivalJudge(double crash_tilt_deg, double time_limit_s);
  void observe(const RunSample& sample) override { flights_.observe(sample); }
  std::optional<Verdict> verdict(const RunSample& sample, const ProcessStates& p) override;
  double max_tilt_deg() const override { return flights_.max_tilt_deg(); }

 private:
  double crash_tilt_deg_;
  double time_limit_s_;
  FlightLog flights_;
};

struct TreasureHuntField;

//! The judge a scenario names (`judge:`), its parameters from `models_dir`/judges;
//! treasure_hunt needs the arena's `field`.
std::unique_ptr<Judge> make_judge(const std::string& kind, const std::filesystem::path& models_dir,
                                  double platform_radius_m, double time_limit_s,
                                  const TreasureHuntField* field = nullptr);

}  // namespace rig::app
