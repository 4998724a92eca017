// libFuzzer target: the GNSS correction datagram decoder (JSON). What decodes
// must survive encode and decode again unchanged. The dictionary holds the
// protocol's keys and status names.
#include <cstdint>
#include <cstdlib>
#include <span>

#include "firmware_bridge/telemetry/gnss_correction.hpp"

namespace telemetry = firmware_bridge::telemetry;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string error;
  const auto message = telemetry::decode_gnss_correction(std::span(data, size), &error);
  if (!message) {
    if (error.empty()) std::abort();  // a refusal says why
    return 0;
  }
  const std::string again = telemetry::encode(*message);
  const auto round = telemetry::decode_gnss_correction(
      std::span(reinterpret_cast<const std::uint8_t*>(again.data()), again.size()), &error);
  if (!round || !(*round == *message)) std::abort();
  return 0;
}
