#pragma once
// The truth stream: one plain frame per physics step with every body's state,
// every contact and contact event, every switch, and named scalar signals of
// the actors (rotor speeds, battery, flight status). Scoring and the recorder
// consume it; it holds no wall-clock value, so equal seeds give equal frames.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace rig::world {

//! Index of a geom registered with a World.
using GeomId = std::int32_t;
//! Index of a body registered with a World.
using BodyId = std::int32_t;
//! Index of an actor registered with a World.
using ActorId = std::int32_t;

//! State of one rigid body.
struct BodyTruth {
  BodyId body = -1;                                                  //!< world body index
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();               //!< position [m]
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();  //!< orientation
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();             //!< linear velocity [m/s]
  Eigen::Vector3d w_world_rad_s = Eigen::Vector3d::Zero();           //!< angular velocity [rad/s]
};

//! A touching geom pair in this step (geom_a < geom_b).
struct ContactTruth {
  GeomId geom_a = -1;                                   //!< lower geom index
  GeomId geom_b = -1;                                   //!< higher geom index
  int points = 0;                                       //!< contact points of the pair
  double max_depth_m = 0.0;                             //!< deepest penetration [m]
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();  //!< mean contact position [m]
};

//! A geom pair that started or stopped touching in this step.
struct ContactEvent {
  enum class Kind : std::uint8_t { kBegin, kEnd };
  Kind kind = Kind::kBegin;  //!< began or ended
  GeomId geom_a = -1;        //!< lower geom index
  GeomId geom_b = -1;        //!< higher geom index
};

//! A binary switch of an actor (foot micro switches, gripper switch).
struct SwitchTruth {
  ActorId actor = -1;   //!< owner
  int index = 0;        //!< switch number within the actor
  bool closed = false;  //!< true when pressed
};

//! A named scalar of an actor; `name` points at a string literal of the actor.
struct SignalTruth {
  ActorId actor = -1;     //!< owner
  const char* name = "";  //!< static name, e.g. "battery_soc"
  double value = 0.0;     //!< value in the unit its name says
};

//! Everything true about the world after one step.
struct TruthFrame {
  std::int64_t step = 0;                                     //!< steps since start
  double t_s = 0.0;                                          //!< simulated time [s]
  Eigen::Vector3d wind_world_m_s = Eigen::Vector3d::Zero();  //!< wind [m/s]
  std::vector<BodyTruth> bodies;                             //!< every registered body
  std::vector<ContactTruth> contacts;                        //!< touching pairs, sorted
  std::vector<ContactEvent> events;                          //!< begin/end this step
  std::vector<SwitchTruth> switches;                         //!< actor switches
  std::vector<SignalTruth> signals;                          //!< actor signals
};

}  // namespace rig::world
