#include "autonomy/drivers/dji_driver_config.hpp"

namespace autonomy::drivers {

void DjiDriverConfig::load_timing(const firmware_bridge::params::ParameterNode& driver) {
  ack_timeout_s = driver.number("ack_timeout_s");
  activation_timeout_s = driver.number("activation_timeout_s");
  control_period_s = driver.number("control_period_s");
  broadcast_timeout_s = driver.number("broadcast_timeout_s");
  reconnect_interval_s = driver.number("reconnect_interval_s");
  const auto codes = driver.numbers("frequency_codes", frequency_codes.size());
  for (std::size_t i = 0; i < codes.size(); ++i) {
    if (codes[i] < 0 || codes[i] > 5 || codes[i] != static_cast<int>(codes[i])) {
      driver.fail("frequency_codes", "codes 0-5");
    }
    frequency_codes[i] = static_cast<std::uint8_t>(codes[i]);
  }
}

}  // namespace autonomy::drivers
