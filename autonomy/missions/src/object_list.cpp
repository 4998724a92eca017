#include "autonomy/missions/object_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autonomy::missions {

namespace {
double distance(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}
}  // namespace

std::array<double, 2> KnownObject::predicted(double t_s) const {
  const double dt = std::max(0.0, t_s - last_seen_s);
  return {p_world_m[0] + v_world_m_s[0] * dt, p_world_m[1] + v_world_m_s[1] * dt};
}

int ObjectList::add(const ObjectSighting& s) {
  KnownObject* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (KnownObject& o : objects_) {
    if (o.colour != s.colour || o.status == ObjectStatus::delivered) continue;
    const double d = distance(o.predicted(s.stamp_s), s.p_world_m);
    const double unseen_s = std::clamp(s.stamp_s - o.last_seen_s, 0.0, p_.association_growth_s);
    const double radius = p_.association_radius_m + p_.max_object_speed_m_s * unseen_s;
    if (d <= radius && d < best_d) best = &o, best_d = d;
  }
  if (!best) {
    KnownObject o;
    o.id = next_id_++;
    o.colour = s.colour;
    o.pickable = s.pickable;
    o.first_seen_s = s.stamp_s;
    objects_.push_back(o);
    best = &objects_.back();
  }
  retry_if_due(*best, s.stamp_s);
  best->p_world_m = s.p_world_m;
  best->last_seen_s = std::max(best->last_seen_s, s.stamp_s);
  ++best->sightings;
  best->track.emplace_back(s.stamp_s, s.p_world_m);
  while (!best->track.empty() && best->track.front().first < s.stamp_s - p_.velocity_window_s)
    best->track.pop_front();
  update_velocity(*best);
  return best->id;
}

void ObjectList::update_velocity(KnownObject& o) const {
  // Least-squares slope of position over time in the window.
  const std::size_t n = o.track.size();
  if (n < 3 || o.track.back().first - o.track.front().first < 0.5 * p_.velocity_window_s) return;
  double st = 0, sx = 0, sy = 0, stt = 0, stx = 0, sty = 0;
  const double t0 = o.track.front().first;
  for (const auto& [t, p] : o.track) {
    const double u = t - t0;
    st += u, sx += p[0], sy += p[1], stt += u * u, stx += u * p[0], sty += u * p[1];
  }
  const double den = n * stt - st * st;
  if (den <= 0) return;
  const std::array<double, 2> v{(n * stx - st * sx) / den, (n * sty - st * sy) / den};
  o.moving = std::hypot(v[0], v[1]) > p_.moving_speed_m_s;
  o.v_world_m_s = o.moving ? v : std::array<double, 2>{0, 0};
}

std::optional<int> ObjectList::nearest_available(const std::array<double, 2>& p_world_m,
                                                 double t_s) const {
  std::optional<int> best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const KnownObject& o : objects_) {
    if (o.status != ObjectStatus::available || !o.pickable) continue;
    // Stale objects come after every fresh one, nearest first among each.
    const double stale = t_s - o.last_seen_s > p_.stale_after_s ? 1e6 : 0.0;
    const double cost = stale + distance(o.predicted(t_s), p_world_m);
    if (cost < best_cost) best = o.id, best_cost = cost;
  }
  return best;
}

void ObjectList::skip(KnownObject& o, double t_s) {
  o.status = ObjectStatus::skipped;
  o.skipped_s = t_s;
  ++o.skips;
}

void ObjectList::retry_if_due(KnownObject& o, double t_s) const {
  if (o.status != ObjectStatus::skipped) return;
  const double wait_s = p_.retry_skipped_after_s * std::ldexp(1.0, std::min(o.skips - 1, 30));
  if (t_s - o.skipped_s < wait_s) return;
  o.status = ObjectStatus::available;
  o.attempts = std::max(0, p_.max_attempts - 1);  // one more try, then skipped again
}

bool ObjectList::failed_pick(int id, double t_s) {
  KnownObject* o = find(id);
  if (!o) return false;
  if (++o->attempts >= p_.max_attempts) skip(*o, t_s);
  return o->status == ObjectStatus::skipped;
}

void ObjectList::not_found(int id, double t_s) {
  if (KnownObject* o = find(id)) skip(*o, t_s);
}

void ObjectList::delivered(int id) {
  if (KnownObject* o = find(id)) o->status = ObjectStatus::delivered;
}

void ObjectList::dropped(int id, const std::array<double, 2>& p_world_m, double t_s) {
  KnownObject* o = find(id);
  if (!o) return;
  o->p_world_m = p_world_m;
  o->v_world_m_s = {0, 0};
  o->moving = false;
  o->track.clear();
  o->last_seen_s = t_s;
  o->status = ObjectStatus::available;
}

const KnownObject* ObjectList::get(int id) const {
  for (const KnownObject& o : objects_)
    if (o.id == id) return &o;
  return nullptr;
}

KnownObject* ObjectList::find(int id) {
  return const_cast<KnownObject*>(static_cast<const ObjectList*>(this)->get(id));
}

int ObjectList::available_count() const {
  int n = 0;
  for (const KnownObject& o : objects_) n += o.status == ObjectStatus::available && o.pickable;
  return n;
}

}  // namespace autonomy::missions
