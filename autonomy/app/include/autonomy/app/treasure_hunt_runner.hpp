#pragma once
// The treasure hunt's part of a control step (mission: treasure_hunt): the laser
// height correction fed from the payload node's LIDAR, the picking camera's
// perception (ObjectTracker), and the mission state machine. The app gives it the
// step's flight-controller state, the payload node's newest status and the last
// climb it commanded; it returns the mission's outputs with the state's height
// replaced by the laser-corrected height above the ground, which the MPC then uses.
#include <memory>
#include <optional>
#include <vector>

#include "autonomy/app/fc_state.hpp"
#include "autonomy/app/object_tracker.hpp"
#include "autonomy/estimation/laser_height.hpp"
#include "autonomy/missions/treasure_hunt_mission.hpp"
#include "firmware_bridge/payload/payload_codec.hpp"

namespace autonomy::app {

struct TreasureHuntStepInputs {
  bool has_authority = false;
  std::optional<firmware_bridge::payload::Status> payload;  //!< newest status, if any
  std::vector<firmware_bridge::payload::Status> statuses;   //!< every status since the last step
  bool payload_alive = false;                               //!< status within its timeout
  std::optional<double> battery_fraction;                   //!< from the broadcast
  Eigen::Quaterniond q_ned_frd = Eigen::Quaterniond::Identity();  //!< attitude now
  double commanded_climb_m_s = 0;                                 //!< last movement command
};

class TreasureHuntRunner {
 public:
  TreasureHuntRunner(missions::TreasureHuntParams mission, estimation::LaserHeightParams laser,
                     std::unique_ptr<ObjectTracker> objects, double body_height_on_feet_m);

  //! One control step. `s` is changed: its height becomes the corrected height.
  missions::TreasureHuntOutputs step(FcState& s, const TreasureHuntStepInputs& in);
  ObjectTracker& objects() { return *objects_; }
  const estimation::LaserHeightCorrection& laser() const { return laser_; }
  std::string summary() const;

 private:
  void update_height(const FcState& s, const TreasureHuntStepInputs& in);

  missions::TreasureHuntMission mission_;
  estimation::LaserHeightCorrection laser_;
  std::unique_ptr<ObjectTracker> objects_;
  double body_height_on_feet_m_;
};

}  // namespace autonomy::app
