#pragma once
// Little-endian loads and stores of integers at a byte pointer, written byte by
// byte so they hold on any host and at any alignment. The caller owns the bounds:
// `p` must have sizeof(T) bytes. Compilers turn each into one move.

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace firmware_bridge::bytes {

//! Writes `v` at `p` little-endian (sizeof(T) bytes).
template <std::integral T>
constexpr void store_le(std::uint8_t* p, T v) {
  using U = std::make_unsigned_t<T>;
  const U u = static_cast<U>(v);
  for (std::size_t i = 0; i < sizeof(T); ++i) p[i] = static_cast<std::uint8_t>(u >> (8 * i));
}

//! Reads a little-endian T at `p` (sizeof(T) bytes).
template <std::integral T>
constexpr T load_le(const std::uint8_t* p) {
  using U = std::make_unsigned_t<T>;
  U u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) u = static_cast<U>(u | (U{p[i]} << (8 * i)));
  return static_cast<T>(u);
}

}  // namespace firmware_bridge::bytes
