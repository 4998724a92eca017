#pragma once
// A 64-bit FNV-1a hash over bytes, for tests that pin or compare exact outputs
// (rendered frames, physics traces) without storing them.

#include <cstddef>
#include <cstdint>

namespace test_support {

struct ByteHash {
  std::uint64_t value = 1469598103934665603ULL;  // FNV-1a 64-bit offset basis

  void add(const void* data, std::size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) value = (value ^ bytes[i]) * 1099511628211ULL;
  }
  void add(double v) { add(&v, sizeof v); }
};

}  // namespace test_support
