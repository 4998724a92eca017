// libFuzzer target: the payload node's CAN codec. The input is a list of
// 16-byte frames in the wire layout of `struct can_frame` (what the CAN-over-UDP
// bus carries and a candump capture holds); each goes through the transport's
// decoder, the codec conversion and the stateful payload decoder, on the
// default identifiers. A frame the decoder accepts must encode back to the
// same identifier, length and data bytes.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <variant>

#include "firmware_bridge/payload/can_conversion.hpp"
#include "firmware_bridge/payload/payload_codec.hpp"
#include "firmware_bridge/transport/can_frame.hpp"

namespace payload = firmware_bridge::payload;
namespace transport = firmware_bridge::transport;

namespace {

payload::PayloadFrame encode_again(const payload::PayloadIds& ids, const payload::Message& m) {
  if (const auto* s = std::get_if<payload::Status>(&m)) return payload::encode_status(ids, *s);
  if (const auto* h = std::get_if<payload::Heartbeat>(&m))
    return payload::encode_heartbeat(ids, *h);
  return payload::encode_magnet_command(ids, std::get<payload::MagnetCommand>(m));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const payload::PayloadIds ids;
  payload::Decoder decoder(ids);
  for (std::size_t at = 0; at + transport::kCanWireSize <= size; at += transport::kCanWireSize) {
    const auto can = transport::decode_can_frame(std::span(data + at, transport::kCanWireSize));
    if (!can) continue;
    const auto frame = payload::from_can_frame(*can);
    if (!frame) continue;
    const auto stateless = payload::decode(ids, *frame);
    const auto message = decoder.push(*frame);
    if (message.has_value() != std::holds_alternative<payload::Message>(stateless)) std::abort();
    if (!message) continue;
    const auto again = encode_again(ids, *message);
    if (again.id != frame->id || again.dlc != frame->dlc ||
        !std::equal(again.data.begin(), again.data.begin() + again.dlc, frame->data.begin()))
      std::abort();
  }
  return 0;
}
