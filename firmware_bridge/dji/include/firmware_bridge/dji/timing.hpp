#pragma once
// Time on the DJI broadcast, declared once for the emulator and the driver.
//
// The N1 stamps its broadcast (item 0, TimeStamp) in ticks of 1/400 s since it
// started, plus the nanoseconds within the tick: `ticks/400 + ns·1e-9` seconds
// (docs/protocols/dji-open.md). Its items go out at 100, 50, 10 or 1 Hz (the
// frequency codes), so the fastest broadcast period is 4 ticks.
//
// An onboard computer's control period (one movement-control frame each) is a
// whole number of broadcast periods: ControlTiming holds both in ticks, built
// from data (the time item's rate in models/devices/flight_controller.yaml, the
// control period in the autonomy's configuration), and tells which broadcast
// closes a control period.
//
//   ticks          0   4   8   12  16  20      (0.02 s control period, 100 Hz time item)
//   period         0   0   1   1   2   2
//   closes period      x       x       x

#include <cstdint>

#include "firmware_bridge/dji/messages.hpp"

namespace firmware_bridge::dji {

//! The broadcast clock's rate [ticks/s] (Onboard-SDK 3.x TimeStamp.time).
inline constexpr std::uint32_t kTicksPerSecond = 400;
//! One tick [s].
inline constexpr double kSecondsPerTick = 1.0 / kTicksPerSecond;
//! One tick [ns].
inline constexpr std::int64_t kNsPerTick = 1'000'000'000 / kTicksPerSecond;
//! The fastest broadcast rate (frequency code hz100) [Hz]; the N1's broadcast schedule.
inline constexpr unsigned kMaxBroadcastHz = 100;

//! Seconds of a time stamp (the driver's flight-controller time) [s].
inline double seconds(const TimeStamp& t) {
  return t.ticks * kSecondsPerTick + t.ns * 1e-9;
}

//! The time item's period and the onboard control period, in ticks.
struct ControlTiming {
  std::uint32_t ticks_per_broadcast = 4;  //!< period of the time item [ticks] (100 Hz)
  std::uint32_t ticks_per_period = 8;     //!< control period [ticks] (50 Hz)

  //! From the time item's rate [Hz] and the control period [s]. Throws
  //! std::invalid_argument unless the rate is a broadcast rate (1, 10, 50, 100 Hz) and
  //! the period a whole number (at least one) of its broadcast periods.
  static ControlTiming from_rates(unsigned time_item_hz, double control_period_s);

  //! The control period a broadcast stamped `ticks` falls in.
  std::uint32_t period_of(std::uint32_t ticks) const { return ticks / ticks_per_period; }
  //! True for the last broadcast of its control period (the next one starts a new period).
  bool closes_period(std::uint32_t ticks) const {
    return (ticks + ticks_per_broadcast) % ticks_per_period == 0;
  }
  //! Start of control period `period` [s].
  double period_start_s(std::uint32_t period) const {
    return period * ticks_per_period / static_cast<double>(kTicksPerSecond);
  }
  //! The control period [s].
  double control_period_s() const { return ticks_per_period * kSecondsPerTick; }
};

}  // namespace firmware_bridge::dji
