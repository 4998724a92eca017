#pragma once
// SHA-256 (OpenSSL) of a text, as lower-case hex: run folders are named by the
// hash of their run specification, sampling seeds derived from labels.

#include <cstdint>
#include <string>
#include <string_view>

namespace rig::campaign {

//! The SHA-256 of `text` as 64 lower-case hex digits.
std::string sha256_hex(std::string_view text);
//! The first 8 bytes of SHA-256(`text`), big-endian: a seed from a label.
std::uint64_t seed_from_text(std::string_view text);

}  // namespace rig::campaign
