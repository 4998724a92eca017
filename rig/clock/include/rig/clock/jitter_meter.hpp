#pragma once
// Jitter of each device's output period in wall time (realtime mode): for every
// output after the first, |period - nominal| is one sample; the report gives
// p50, p99 and max per device, plus the mean period and the count.

#include <cstdint>
#include <string>
#include <vector>

namespace rig::clock {

//! Jitter figures of one device.
struct JitterStats {
  std::string device;              //!< device name
  std::int64_t nominal_period_ns;  //!< expected period [ns]
  std::int64_t outputs = 0;        //!< outputs recorded
  double mean_period_ns = 0.0;     //!< mean measured period [ns]
  double p50_ns = 0.0;             //!< median |period - nominal| [ns]
  double p99_ns = 0.0;             //!< 99th percentile [ns]
  double max_ns = 0.0;             //!< largest [ns]
};

class JitterMeter {
 public:
  //! Registers a device; returns its index.
  int add_device(const std::string& name, std::int64_t nominal_period_ns);
  //! An output of `device` left at wall time `wall_ns`.
  void record(int device, std::int64_t wall_ns);
  //! Figures of every device, in registration order.
  std::vector<JitterStats> report() const;
  //! Figures of one device.
  JitterStats report(int device) const;

 private:
  struct Device {
    std::string name;
    std::int64_t nominal_ns;
    std::int64_t last_ns = 0;
    std::int64_t first_ns = 0;
    std::int64_t outputs = 0;
    std::vector<std::int64_t> jitter_ns;
  };
  std::vector<Device> devices_;
};

//! Nearest-rank percentile `p` in [0, 100] of `values` (empty: 0).
double percentile(std::vector<std::int64_t> values, double p);

}  // namespace rig::clock
