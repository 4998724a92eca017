#pragma once
// When the control step runs, in flight-controller time. The broadcast clock
// is cut into control periods of whole broadcast periods (ControlTiming); the
// step of a period runs on the broadcast that closes it, after every input
// stamped before it. If that broadcast was lost, the first one of a later
// period stands in for it, so a lost frame costs latency, not a step.

#include <cstdint>
#include <optional>

#include "autonomy/drivers/dji_driver_config.hpp"
#include "firmware_bridge/dji/timing.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::app {

//! One control period of flight-controller time.
struct ControlPeriod {
  std::uint32_t index = 0;  //!< periods since the flight controller started
  double start_s = 0;       //!< its start [s]
  double end_s = 0;         //!< its end, the next one's start [s]
};

class StepTrigger {
 public:
  explicit StepTrigger(firmware_bridge::dji::ControlTiming timing) : timing_(timing) {}

  //! A broadcast with a time item stamped `ticks`: the period whose step is due now, if any.
  std::optional<ControlPeriod> on_broadcast(std::uint32_t ticks);
  //! The period of the last step that fell due; none before the first.
  std::optional<std::uint32_t> last_period() const { return last_period_; }
  //! The period `index` with its times.
  ControlPeriod period(std::uint32_t index) const;
  const firmware_bridge::dji::ControlTiming& timing() const { return timing_; }

 private:
  firmware_bridge::dji::ControlTiming timing_;
  std::optional<std::uint32_t> last_period_;
};

//! The autonomy's control timing from data: the time item's rate after the driver's
//! frequency command (`fc_params`: the root of models/devices/flight_controller.yaml,
//! for a code that keeps the default) and the control period (`control_period_s`, else
//! the driver's). Throws firmware_bridge::params::ParameterError naming the file.
firmware_bridge::dji::ControlTiming control_timing(
    const firmware_bridge::params::ParameterNode& fc_params, const drivers::DjiDriverConfig& driver,
    std::optional<double> control_period_s);

}  // namespace autonomy::app
