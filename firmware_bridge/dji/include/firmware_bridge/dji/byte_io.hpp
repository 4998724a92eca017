#pragma once
// Little-endian packed writer and reader over caller-owned bytes, used by the
// typed messages. Both are bounds-checked: the writer stops and flags overflow,
// the reader flags a short buffer, so decoding untrusted input never reads
// past its end.

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>

namespace firmware_bridge::dji {

//! A payload of at most one frame's data, on the stack.
struct Payload {
  std::array<std::uint8_t, 1007> bytes;  //!< storage (kMaxDataSize); only [0, size) is defined
  std::size_t size = 0;                    //!< bytes used
  //! The written bytes.
  std::span<const std::uint8_t> view() const { return {bytes.data(), size}; }
};

class ByteWriter {
 public:
  explicit ByteWriter(Payload& p) : p_(p) { p_.size = 0; }
  //! Appends raw bytes.
  void bytes(std::span<const std::uint8_t> b) {
    if (p_.size + b.size() > p_.bytes.size()) {
      overflow_ = true;
      return;
    }
    if (!b.empty()) std::memcpy(p_.bytes.data() + p_.size, b.data(), b.size());
    p_.size += b.size();
  }
  //! Appends an arithmetic value little-endian.
  template <typename T>
  void put(T v) {
    static_assert(std::endian::native == std::endian::little, "codec assumes a little-endian host");
    std::array<std::uint8_t, sizeof(T)> raw;
    std::memcpy(raw.data(), &v, sizeof(T));
    bytes(raw);
  }
  //! True if anything did not fit.
  bool overflow() const { return overflow_; }

 private:
  Payload& p_;
  bool overflow_ = false;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const std::uint8_t> b) : b_(b) {}
  //! Reads an arithmetic value little-endian (0 and flags short input past the end).
  template <typename T>
  T get() {
    T v{};
    if (pos_ + sizeof(T) > b_.size()) {
      short_ = true;
      pos_ = b_.size();
      return v;
    }
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  //! Copies `out.size()` bytes.
  void bytes(std::span<std::uint8_t> out) {
    if (pos_ + out.size() > b_.size()) {
      short_ = true;
      pos_ = b_.size();
      return;
    }
    if (!out.empty()) std::memcpy(out.data(), b_.data() + pos_, out.size());
    pos_ += out.size();
  }
  //! Bytes left.
  std::size_t remaining() const { return b_.size() - pos_; }
  //! True if a read ran past the end.
  bool short_read() const { return short_; }

 private:
  std::span<const std::uint8_t> b_;
  std::size_t pos_ = 0;
  bool short_ = false;
};

}  // namespace firmware_bridge::dji
