// libFuzzer target: the downlink datagram decoder (JSON). What decodes must
// survive encode and decode again unchanged: the receiver's view of a message
// is the sender's. The dictionary holds the protocol's keys.
#include <cstdint>
#include <cstdlib>
#include <span>

#include "firmware_bridge/telemetry/downlink.hpp"

namespace telemetry = firmware_bridge::telemetry;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string error;
  const auto message = telemetry::decode_downlink(std::span(data, size), &error);
  if (!message) {
    if (error.empty()) std::abort();  // a refusal says why
    return 0;
  }
  const std::string again = telemetry::encode(*message);
  const auto round = telemetry::decode_downlink(
      std::span(reinterpret_cast<const std::uint8_t*>(again.data()), again.size()), &error);
  if (!round || !(*round == *message)) std::abort();
  return 0;
}
