// libFuzzer target: the frame stream decoder. The first byte chooses the size
// of the pieces the rest is fed in; the custom mutator keeps header CRCs right
// (header_repair.hpp). The decoder's limit is 64 KiB so that fuzzed sizes can
// be both accepted and refused. Every frame popped must satisfy the protocol's
// limits and carry exactly the payload its header announces.
#include <cstdint>
#include <cstdlib>
#include <span>

#include "firmware_bridge/camera/frame_codec.hpp"
#include "header_repair.hpp"

namespace camera = firmware_bridge::camera;

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int) {
  return camera_fuzz::mutate_and_repair(data, size, max_size);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  constexpr std::size_t kLimit = 64 * 1024;
  const std::size_t piece = 1 + data[0] * 7;
  const std::span<const std::uint8_t> stream(data + 1, size - 1);
  camera::FrameDecoder decoder(kLimit);
  camera::Frame frame;
  std::uint64_t frames = 0;
  for (std::size_t at = 0; at < stream.size(); at += piece) {
    decoder.feed(stream.subspan(at, std::min(piece, stream.size() - at)));
    if (at > stream.size() / 2) decoder.reset_stream();  // a reconnect mid-stream
    while (decoder.pop(frame)) {
      ++frames;
      if (!camera::header_is_valid(frame.header, kLimit) ||
          frame.payload.size() != frame.header.payload_size)
        std::abort();
    }
  }
  if (decoder.stats().frames != frames || decoder.stats().bytes != stream.size()) std::abort();
  return 0;
}
