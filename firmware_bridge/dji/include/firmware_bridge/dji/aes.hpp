#pragma once
// AES-256-ECB as the DJI OPEN link uses it: the 64-hex-digit app key parsed
// into 32 bytes, applied one 16-byte block at a time, no chaining, no OpenSSL
// padding (the frame's PADDING field carries the length instead). The cipher
// context is created once per key, so encrypting a frame does not allocate.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>

namespace firmware_bridge::dji {

//! AES block size [bytes].
inline constexpr std::size_t kAesBlock = 16;
//! A 256-bit app key.
using AppKey = std::array<std::uint8_t, 32>;

//! Parses the 64 hex digits of a DJI app key; nullopt on any other input.
std::optional<AppKey> parse_app_key(std::string_view hex);

//! One AES-256 key in ECB mode, backed by OpenSSL's libcrypto.
class AesEcb {
 public:
  explicit AesEcb(const AppKey& key);
  ~AesEcb();
  AesEcb(const AesEcb&) = delete;
  AesEcb& operator=(const AesEcb&) = delete;
  AesEcb(AesEcb&&) noexcept;
  AesEcb& operator=(AesEcb&&) noexcept;

  //! Encrypts `in` into `out` (same size, a multiple of 16; may alias). False on misuse.
  bool encrypt(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) const;
  //! Decrypts `in` into `out` (same size, a multiple of 16; may alias). False on misuse.
  bool decrypt(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) const;

 private:
  struct Contexts;
  std::unique_ptr<Contexts> ctx_;
};

}  // namespace firmware_bridge::dji
