#include "autonomy/app/step_trigger.hpp"

#include <stdexcept>

namespace autonomy::app {

namespace dji = firmware_bridge::dji;

std::optional<ControlPeriod> StepTrigger::on_broadcast(std::uint32_t ticks) {
  const std::uint32_t index = timing_.period_of(ticks);
  const bool closes = timing_.closes_period(ticks);
  const bool skipped = last_period_ && index > *last_period_ + 1;
  if (!(closes || skipped) || (last_period_ && index <= *last_period_)) return std::nullopt;
  last_period_ = index;
  return period(index);
}

ControlPeriod StepTrigger::period(std::uint32_t index) const {
  return {index, timing_.period_start_s(index), timing_.period_start_s(index + 1)};
}

dji::ControlTiming control_timing(const firmware_bridge::params::ParameterNode& fc_params,
                                  const drivers::DjiDriverConfig& driver,
                                  std::optional<double> control_period_s) {
  const auto code = static_cast<dji::FrequencyCode>(driver.frequency_codes[0]);
  const auto hz = dji::frequency_hz(code);
  const unsigned time_item_hz =
      hz ? *hz
         : static_cast<unsigned>(
               fc_params.child("broadcast_default_rates").integer("time_hz", 0, 100));
  try {
    return dji::ControlTiming::from_rates(time_item_hz,
                                          control_period_s.value_or(driver.control_period_s));
  } catch (const std::invalid_argument& e) {
    throw firmware_bridge::params::ParameterError(fc_params.file() +
                                                  ": the autonomy's control timing: " + e.what());
  }
}

}  // namespace autonomy::app
