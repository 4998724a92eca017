#pragma once
// The treasure hunt's world model of pickable objects (paper Sec. 6.2): every
// detection, already in the field frame, joins the nearest known object of its
// colour within association_radius_m or starts a new one. An object seen moving
// (its sightings over velocity_window_s fit a speed above moving_speed_m_s) is
// "moving" and carries a velocity for the interception; the paper's objects were
// slow enough that it needed none, ours may move at the rules' 5 km/h.
//
// Objects are never forgotten: a failed pick is counted on the object, after
// max_attempts it is skipped, as is one not found where it was looked for; a
// delivered one is done. A skipped object seen again retry_skipped_after_s after
// it was skipped is available again for one more try, the wait doubling with
// every skip: a disk that moved on or was missed twice is not lost for the rest
// of the hunt, and a false detection costs ever less. What was not seen for
// stale_after_s is still listed (the MAV may come back) but no longer chosen
// while fresher ones exist.
#include <array>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace autonomy::missions {

struct ObjectListParams {
  double association_radius_m = 1.0;  //!< a sighting this close to a known object is it [m]
  //! The radius grows by this speed times the time since the object was last seen, for at
  //! most association_growth_s: a disk on a moving base not yet known to move is still it.
  double max_object_speed_m_s = 1.5;
  double association_growth_s = 2.0;
  double velocity_window_s = 2.0;  //!< sightings used for the velocity [s]
  double moving_speed_m_s = 0.15;  //!< faster than this the object is moving [m/s]
  double stale_after_s = 120.0;    //!< not seen this long: chosen last [s]
  int max_attempts = 2;            //!< failed picks before the object is skipped
  //! A skipped object seen again this long after its first skip is tried once more [s];
  //! the wait doubles with each further skip.
  double retry_skipped_after_s = 60.0;
};

//! One detection in the field frame.
struct ObjectSighting {
  double stamp_s = 0;                 //!< image time (flight-controller clock) [s]
  std::string colour;                 //!< colour class ("red", ...)
  bool pickable = true;               //!< a disk (the orange objects are not for one MAV)
  std::array<double, 2> p_world_m{};  //!< centre on the ground [m]
  double score = 0;                   //!< detector score [1]
  //! The centre relative to the body origin at the image time, in field axes [m]: what
  //! the image itself measures, without the position estimate's noise (none: unknown).
  std::optional<std::array<double, 2>> p_from_body_m;
};

enum class ObjectStatus { available, skipped, delivered };

struct KnownObject {
  int id = 0;
  std::string colour;
  bool pickable = true;
  std::array<double, 2> p_world_m{};    //!< last estimate [m]
  std::array<double, 2> v_world_m_s{};  //!< zero unless moving [m/s]
  bool moving = false;
  double first_seen_s = 0, last_seen_s = 0;
  int sightings = 0;
  int attempts = 0;  //!< failed picks so far
  ObjectStatus status = ObjectStatus::available;
  int skips = 0;                                               //!< times skipped
  double skipped_s = 0.0;                                      //!< when last skipped [s]
  std::deque<std::pair<double, std::array<double, 2>>> track;  //!< recent (stamp, position)
  //! The position predicted to `t_s` with the velocity.
  std::array<double, 2> predicted(double t_s) const;
};

class ObjectList {
 public:
  explicit ObjectList(ObjectListParams p) : p_(p) {}

  //! Adds one sighting; returns the id of the object it belongs to.
  int add(const ObjectSighting& s);
  //! The available pickable object nearest to `p_world_m` at `t_s`, fresh ones first.
  std::optional<int> nearest_available(const std::array<double, 2>& p_world_m, double t_s) const;
  //! Counts a failed pick at `t_s`; after max_attempts the object is skipped. Returns true then.
  bool failed_pick(int id, double t_s);
  void delivered(int id);
  //! Looked for where it was at `t_s` and not seen: skipped (a false detection or gone on).
  void not_found(int id, double t_s);
  //! A held disk fell near `p_world_m`: the object is there again, available.
  void dropped(int id, const std::array<double, 2>& p_world_m, double t_s);
  const KnownObject* get(int id) const;
  const std::vector<KnownObject>& all() const { return objects_; }
  int available_count() const;

 private:
  KnownObject* find(int id);
  static void skip(KnownObject& o, double t_s);
  void retry_if_due(KnownObject& o, double t_s) const;
  void update_velocity(KnownObject& o) const;

  ObjectListParams p_;
  std::vector<KnownObject> objects_;
  int next_id_ = 1;
};

}  // namespace autonomy::missions
