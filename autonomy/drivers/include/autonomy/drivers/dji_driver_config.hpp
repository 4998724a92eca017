#pragma once
// Settings of the DJI driver: the app registration (from the autonomy's
// configuration) and the timing (models/devices/flight_controller.yaml, key
// `driver`).

#include <array>
#include <cstdint>
#include <string>

#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::drivers {

struct DjiDriverConfig {
  std::uint32_t app_id = 0;           //!< developer app id
  std::string app_key_hex;            //!< 64 hex digits; installed after activation
  std::string bundle_id;              //!< up to 32 characters, sent with activation
  std::uint32_t api_level = 2;        //!< activation API level of SDK 3.x
  bool encrypt = false;               //!< encrypt requests after activation (off in SDK 3.3+)
  double ack_timeout_s = 0.1;         //!< wait for an ACK
  double activation_timeout_s = 1.0;  //!< wait for the activation ACK
  double control_period_s = 0.02;     //!< movement-control period (50 Hz)
  double broadcast_timeout_s = 0.2;   //!< broadcast silence marking the link stale
  double reconnect_interval_s = 0.2;  //!< between reopen attempts
  //! Broadcast frequency codes sent at handshake (slot per item; 5 = keep).
  std::array<std::uint8_t, 16> frequency_codes{4, 4, 4, 4, 4, 4, 0, 3, 0, 2, 1, 2, 5, 5, 5, 5};

  //! Reads the timing from a `driver` node (app fields are left as they are).
  void load_timing(const firmware_bridge::params::ParameterNode& driver);
};

}  // namespace autonomy::drivers
