#include "autonomy/missions/relative_servo.hpp"

#include <algorithm>

namespace autonomy::missions {

namespace {
constexpr double kHistoryS = 1.0;       // images arrive within this (latency and rate)
constexpr double kMinImageGapS = 0.01;  // two images closer than this: as if this far apart
}  // namespace

void RelativeServo::reset(double t_s) {
  initialised_ = false;
  t_s_ = t_s;
  last_image_s_ = -1e300;
  bias_m_s_ = {0, 0};
  history_.clear();
}

void RelativeServo::predict(double t_s, const std::array<double, 2>& v_mav_m_s,
                            const std::array<double, 2>& v_object_m_s) {
  // d(offset)/dt = v_object - v_true = v_object - (v_estimate - error).
  for (int i = 0; i < 2; ++i) v_relative_m_s_[i] = v_object_m_s[i] - v_mav_m_s[i] + bias_m_s_[i];
  if (!initialised_) {
    t_s_ = t_s;
    return;
  }
  const double dt = std::max(0.0, t_s - t_s_);
  for (int i = 0; i < 2; ++i) offset_m_[i] += v_relative_m_s_[i] * dt;
  t_s_ = t_s;
  history_.emplace_back(t_s, offset_m_);
  while (!history_.empty() && history_.front().first < t_s - kHistoryS) history_.pop_front();
}

void RelativeServo::correct(double stamp_s, const std::array<double, 2>& p_from_body_m) {
  if (!initialised_) {
    // Carried from the exposure to now with the relative velocity.
    const double dt = std::max(0.0, t_s_ - stamp_s);
    for (int i = 0; i < 2; ++i) offset_m_[i] = p_from_body_m[i] + v_relative_m_s_[i] * dt;
    initialised_ = true;
    history_.clear();
    history_.emplace_back(t_s_, offset_m_);
    last_image_s_ = stamp_s;
    return;
  }
  // The offset predicted for the exposure: the newest not after it.
  auto at = history_.end();
  for (auto it = history_.begin(); it != history_.end() && it->first <= stamp_s + 1e-9; ++it)
    at = it;
  const std::array<double, 2>& predicted = at != history_.end() ? at->second : offset_m_;
  std::array<double, 2> innovation{};
  for (int i = 0; i < 2; ++i) innovation[i] = p_from_body_m[i] - predicted[i];
  // The innovation grew over the time since the previous image: divided by it, it is the
  // velocity error that image implies. The estimate follows it as a first-order filter
  // over that time, and never by more than all of it: images 10 per second and one in
  // 3 s (the box search takes them only while level and slow) alike.
  const double since_s = std::max(stamp_s - last_image_s_, kMinImageGapS);
  const double share = std::min(1.0, p_.bias_gain_1_s * since_s);
  // What the velocity error takes in is not left in the offset to be counted again by the
  // next image (that overshot by half with images seconds apart).
  const double position_share = std::max(p_.position_gain, share);
  for (int i = 0; i < 2; ++i) {
    const double shift = position_share * innovation[i];
    offset_m_[i] += shift;
    for (auto& [t, o] : history_) o[i] += shift;
    bias_m_s_[i] = std::clamp(bias_m_s_[i] + share * innovation[i] / since_s, -p_.max_bias_m_s,
                              p_.max_bias_m_s);
  }
  last_image_s_ = std::max(last_image_s_, stamp_s);
}

bool RelativeServo::fresh(double t_s) const {
  return initialised_ && t_s - last_image_s_ <= p_.max_image_age_s;
}

}  // namespace autonomy::missions
