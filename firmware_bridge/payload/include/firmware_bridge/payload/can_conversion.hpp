#pragma once
// Between the codec's PayloadFrame and the transport's CanFrame (11-bit data
// frames only: the payload node never sends extended or remote frames).

#include <optional>

#include "firmware_bridge/payload/payload_codec.hpp"
#include "firmware_bridge/transport/can_frame.hpp"

namespace firmware_bridge::payload {

//! The bus frame of a codec frame.
inline transport::CanFrame to_can_frame(const PayloadFrame& f) {
  transport::CanFrame c;
  c.id = f.id;
  c.dlc = f.dlc;
  for (std::size_t i = 0; i < f.dlc && i < 8; ++i) c.data[i] = f.data[i];
  return c;
}

//! The codec frame of a bus frame; nullopt for extended or remote frames.
inline std::optional<PayloadFrame> from_can_frame(const transport::CanFrame& c) {
  if (c.extended || c.remote) return std::nullopt;
  PayloadFrame f;
  f.id = c.id;
  f.dlc = c.dlc;
  f.data = c.data;
  return f;
}

}  // namespace firmware_bridge::payload
