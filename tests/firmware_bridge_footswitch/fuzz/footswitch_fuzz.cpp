// libFuzzer target: the foot-switch bridge decoder, fed the serial byte stream
// one byte at a time. The custom mutator rewrites the CRC-8 of every 0xA5
// frame after mutation so the fuzzer reaches the reason and sequence checks.
// Besides sanitizer reports, a report whose frame does not re-encode to the
// bytes just fed, or counters that disagree with the reports, is a bug.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "firmware_bridge/footswitch/footswitch_codec.hpp"

namespace fs = firmware_bridge::footswitch;

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int) {
  size = LLVMFuzzerMutate(data, size, max_size);
  for (std::size_t i = 0; i + fs::kFrameSize <= size; ++i) {
    if (data[i] == fs::kStartByte) data[i + 5] = fs::crc8(std::span(data + i + 1, 4));
  }
  return size;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fs::Decoder decoder;
  std::uint64_t reports = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const auto report = decoder.push(data[i]);
    if (!report) continue;
    ++reports;
    // The frame ends at this byte: it must be the encoding of what was decoded.
    const auto wire = fs::encode(*report);
    if (i + 1 < fs::kFrameSize ||
        !std::equal(wire.begin(), wire.end(), data + i + 1 - fs::kFrameSize))
      std::abort();
  }
  if (decoder.counters().frames != reports) std::abort();
  return 0;
}
