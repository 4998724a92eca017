// libFuzzer target: arbitrary bytes into the frame parser, split at a point
// chosen by the first input byte, with and without a key, every accepted
// frame run through the message decoders. Any crash, out-of-bounds read
// (ASan) or UB is a bug; the parser's own invariants are checked too.
#include <cstdint>
#include <cstdlib>
#include <span>

#include "firmware_bridge/dji/aes.hpp"
#include "firmware_bridge/dji/crc.hpp"
#include "firmware_bridge/dji/messages.hpp"
#include "firmware_bridge/dji/parser.hpp"

namespace dji = firmware_bridge::dji;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dji::AesEcb aes(dji::AppKey{});
  const std::span<const std::uint8_t> in(data, size);
  const std::size_t cut = size > 0 ? data[0] % (size + 1) : 0;
  for (const bool with_key : {false, true}) {
    dji::FrameParser parser;
    if (with_key) parser.set_cipher(&aes);
    auto on_frame = [](const dji::FrameView& f) {
      // Invariants of an accepted frame.
      if (f.wire.size() < dji::kHeaderSize || f.wire.size() > dji::kMaxFrameSize) std::abort();
      if (dji::crc16(f.wire.first(dji::kHeaderSize)) != 0) std::abort();
      if (f.wire.size() > dji::kHeaderSize && dji::crc32(f.wire) != 0) std::abort();
      if (f.header.is_ack) {
        (void)dji::AckCode::decode(f.data);
        (void)dji::VersionReply::decode(f.data);
      } else {
        (void)dji::decode_message(f);
      }
    };
    parser.feed(in.first(cut), on_frame);
    parser.feed(in.subspan(cut), on_frame);
    if (parser.buffered() > dji::kMaxFrameSize) std::abort();
  }
  return 0;
}
