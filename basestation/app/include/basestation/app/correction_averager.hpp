#pragma once
// The base station's measurement: the mean of (fix - surveyed position) over
// the fixes of the last `window_s` of GNSS time, in the local NED frame at the
// surveyed position (exact through ECEF). Pure: fixes in, offset out, no I/O
// and no clock but the fixes' own UTC time.
//
// A fix without a position (outage) empties the window: the station says
// `no_fix`, then `surveying` until `min_fixes` new fixes have arrived. Fixes
// without a valid time, or older than the newest one, are counted and skipped.

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>

#include "firmware_bridge/gnss/fix.hpp"
#include "firmware_bridge/gnss/geodetic.hpp"
#include "firmware_bridge/telemetry/gnss_correction.hpp"

namespace basestation::app {

struct AveragerCounters {
  std::uint64_t fixes_used = 0;       //!< fixes with a position added to the window
  std::uint64_t no_fix = 0;           //!< fixes without a position (outage epochs)
  std::uint64_t skipped_no_time = 0;  //!< fixes without a valid UTC time
  std::uint64_t skipped_old = 0;      //!< fixes not newer than the newest one
};

class CorrectionAverager {
 public:
  //! `surveyed`: the antenna's surveyed position (ellipsoid height).
  CorrectionAverager(const firmware_bridge::gnss::Geodetic& surveyed, double window_s,
                     std::uint32_t min_fixes);

  //! Adds one fix; false when it was skipped (no time, or not newer).
  bool add(const firmware_bridge::gnss::GnssFix& fix);

  firmware_bridge::telemetry::CorrectionStatus status() const;
  //! Mean (fix - surveyed) over the window [m, NED]; none unless `correcting`.
  std::optional<Eigen::Vector3d> offset_ned_m() const;
  //! Fixes in the window.
  std::uint32_t fixes() const { return static_cast<std::uint32_t>(window_.size()); }
  //! UTC of the newest fix added, with or without a position [ns since 1970].
  std::optional<std::int64_t> newest_utc_ns() const { return newest_utc_ns_; }
  const AveragerCounters& counters() const { return counters_; }

 private:
  struct Sample {
    std::int64_t utc_ns;
    Eigen::Vector3d offset_ned_m;
  };
  firmware_bridge::gnss::LocalTangentFrame surveyed_;
  std::int64_t window_ns_;
  std::uint32_t min_fixes_;
  std::deque<Sample> window_;
  Eigen::Vector3d sum_ned_m_ = Eigen::Vector3d::Zero();
  std::optional<std::int64_t> newest_utc_ns_;
  bool last_had_fix_ = false;
  AveragerCounters counters_;
};

}  // namespace basestation::app
