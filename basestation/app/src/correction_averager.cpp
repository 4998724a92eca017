#include "basestation/app/correction_averager.hpp"

#include <cmath>
#include <stdexcept>

namespace basestation::app {

namespace gnss = firmware_bridge::gnss;
using firmware_bridge::telemetry::CorrectionStatus;

CorrectionAverager::CorrectionAverager(const gnss::Geodetic& surveyed, double window_s,
                                       std::uint32_t min_fixes)
    : surveyed_(surveyed), window_ns_(std::llround(window_s * 1e9)), min_fixes_(min_fixes) {
  if (!(window_s > 0)) throw std::invalid_argument("CorrectionAverager: window_s <= 0");
  if (min_fixes == 0) throw std::invalid_argument("CorrectionAverager: min_fixes == 0");
}

bool CorrectionAverager::add(const gnss::GnssFix& fix) {
  if (!fix.time_valid) {
    ++counters_.skipped_no_time;
    return false;
  }
  if (newest_utc_ns_ && fix.utc_time_ns <= *newest_utc_ns_) {
    ++counters_.skipped_old;
    return false;
  }
  newest_utc_ns_ = fix.utc_time_ns;
  const bool has_position =
      fix.fix_type == gnss::FixType::kFix3D || fix.fix_type == gnss::FixType::kGnssDeadReckoning;
  last_had_fix_ = has_position;
  if (!has_position) {
    ++counters_.no_fix;
    window_.clear();
    sum_ned_m_.setZero();
    return true;
  }
  ++counters_.fixes_used;
  const gnss::Ned ned = surveyed_.to_ned(
      {fix.latitude_deg, fix.longitude_deg, fix.altitude_msl_m + fix.geoid_separation_m});
  const Eigen::Vector3d offset(ned.north_m, ned.east_m, ned.down_m);
  window_.push_back({fix.utc_time_ns, offset});
  sum_ned_m_ += offset;
  // Keep the fixes of the last window_s: at 5 Hz and 2 s, the newest ten.
  while (!window_.empty() && window_.front().utc_ns <= fix.utc_time_ns - window_ns_) {
    sum_ned_m_ -= window_.front().offset_ned_m;
    window_.pop_front();
  }
  // Re-sum now and then so removing samples does not accumulate rounding.
  if (counters_.fixes_used % 1024 == 0) {
    sum_ned_m_.setZero();
    for (const auto& s : window_) sum_ned_m_ += s.offset_ned_m;
  }
  return true;
}

CorrectionStatus CorrectionAverager::status() const {
  if (newest_utc_ns_ && !last_had_fix_) return CorrectionStatus::no_fix;
  return window_.size() >= min_fixes_ ? CorrectionStatus::correcting : CorrectionStatus::surveying;
}

std::optional<Eigen::Vector3d> CorrectionAverager::offset_ned_m() const {
  if (status() != CorrectionStatus::correcting) return std::nullopt;
  return sum_ned_m_ / static_cast<double>(window_.size());
}

}  // namespace basestation::app
