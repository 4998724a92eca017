#include "firmware_bridge/dji/timing.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace firmware_bridge::dji {

ControlTiming ControlTiming::from_rates(unsigned time_item_hz, double control_period_s) {
  if (time_item_hz == 0 || kMaxBroadcastHz % time_item_hz != 0) {
    throw std::invalid_argument("time item rate " + std::to_string(time_item_hz) +
                                " Hz: expected a broadcast rate (1, 10, 50 or 100 Hz)");
  }
  ControlTiming t;
  t.ticks_per_broadcast = kTicksPerSecond / time_item_hz;
  const double broadcasts = control_period_s * time_item_hz;
  const double whole = std::round(broadcasts);
  if (!(whole >= 1) || std::abs(broadcasts - whole) > 1e-6) {
    throw std::invalid_argument("control period " + std::to_string(control_period_s) +
                                " s: expected a whole number of the time item's broadcast "
                                "periods (1/" +
                                std::to_string(time_item_hz) + " s)");
  }
  t.ticks_per_period = t.ticks_per_broadcast * static_cast<std::uint32_t>(whole);
  return t;
}

}  // namespace firmware_bridge::dji
