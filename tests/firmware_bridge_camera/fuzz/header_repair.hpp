#pragma once
// Shared by the frame stream fuzz targets: after libFuzzer mutates a stream,
// every 64-byte header that starts with the magic gets its CRC rewritten, so
// mutated headers reach the size and sequence checks instead of failing the CRC.
#include <algorithm>
#include <cstdint>
#include <span>

#include "firmware_bridge/camera/frame_codec.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace camera_fuzz {

inline std::size_t mutate_and_repair(std::uint8_t* data, std::size_t size, std::size_t max_size) {
  namespace camera = firmware_bridge::camera;
  size = LLVMFuzzerMutate(data, size, max_size);
  for (std::size_t i = 0; i + camera::kFrameHeaderSize <= size; ++i) {
    if (!std::equal(camera::kFrameMagic.begin(), camera::kFrameMagic.end(), data + i)) continue;
    const std::uint32_t crc = camera::crc32(std::span(data + i, camera::kFrameHeaderSize - 4));
    for (int b = 0; b < 4; ++b) data[i + 60 + b] = static_cast<std::uint8_t>(crc >> (8 * b));
  }
  return size;
}

}  // namespace camera_fuzz
