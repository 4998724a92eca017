#pragma once
// When each device writes an output, and in which order within a control
// period. Every device has a period and a phase; outputs stamped in
// (t_prev, t] belong to the period that closes at t and are written sorted by
// stamp, then by the device's rank (lower first). Giving the flight
// controller's broadcast the highest rank makes it the last output of each
// period, as the lockstep contract requires (cameras first, FC last): the
// autonomy runs its control step on the broadcast that closes the period.

#include <cstdint>
#include <string>
#include <vector>

namespace rig::clock {

//! One output due.
struct DueOutput {
  int device = -1;            //!< device index
  std::int64_t stamp_ns = 0;  //!< simulated time it is stamped with [ns]
};

class OutputSchedule {
 public:
  //! Adds a device writing every `period_ns` from `phase_ns`; `rank` orders equal stamps.
  int add_device(const std::string& name, std::int64_t period_ns, std::int64_t phase_ns, int rank);
  //! Appends to `out` every output stamped in (`from_ns`, `to_ns`], in writing order.
  void due(std::int64_t from_ns, std::int64_t to_ns, std::vector<DueOutput>& out) const;
  const std::string& name(int device) const {
    return devices_.at(static_cast<std::size_t>(device)).name;
  }
  std::int64_t period_ns(int device) const {
    return devices_.at(static_cast<std::size_t>(device)).period_ns;
  }
  int devices() const { return static_cast<int>(devices_.size()); }

 private:
  struct Device {
    std::string name;
    std::int64_t period_ns;
    std::int64_t phase_ns;
    int rank;
  };
  std::vector<Device> devices_;
};

}  // namespace rig::clock
