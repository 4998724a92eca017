#pragma once
// Streaming parser for DJI OPEN frames (layout in frame.hpp). Fed any number
// of bytes at a time, it finds frames back to back or split across reads,
// resynchronises on the next 0xAA after any rejected candidate (rescanning the
// bytes it had buffered, so a valid frame hidden inside a bad candidate is
// still found), never reads past LEN and never allocates: one fixed buffer of
// the largest frame. Every rejection is counted by reason.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "firmware_bridge/dji/frame.hpp"

namespace firmware_bridge::dji {

//! Why bytes were dropped.
enum class Rejection : std::uint8_t {
  garbage_byte,     //!< a byte outside any candidate frame (not 0xAA)
  bad_header_crc,   //!< CRC16 over bytes 0-11 is not 0
  bad_version,      //!< VER bits not 0
  bad_reserved,     //!< reserved bits or bytes not 0
  bad_length,       //!< LEN 13-15 (no room for CRC32)
  oversize_length,  //!< LEN above the parser's limit
  bad_encryption,   //!< ENC not 0 or 1, or an AES data length not a block multiple
  bad_padding,      //!< PADDING on a plaintext frame, or outside 1-16 / longer than the data
  bad_body_crc,     //!< CRC32 over the whole frame is not 0
  no_key,           //!< encrypted frame while no key is installed
  count_            //!< number of reasons
};

//! Name of a rejection reason, for reports.
std::string_view to_string(Rejection reason);

//! What the parser has seen.
struct ParserCounters {
  std::uint64_t bytes = 0;   //!< bytes fed
  std::uint64_t frames = 0;  //!< frames accepted
  std::array<std::uint64_t, static_cast<std::size_t>(Rejection::count_)> rejected{};  //!< by reason
  //! Count for one reason.
  std::uint64_t of(Rejection r) const { return rejected[static_cast<std::size_t>(r)]; }
  //! Candidate frames rejected (garbage bytes not included).
  std::uint64_t rejected_frames() const;
};

//! An accepted frame; `data` is plaintext (decrypted, padding dropped) and
//! stays valid until the next call to feed().
struct FrameView {
  FrameHeader header;                  //!< session, ACK flag, encryption, SEQ
  std::span<const std::uint8_t> data;  //!< command: set, id, payload; ACK: payload
  std::span<const std::uint8_t> wire;  //!< the frame as received
  //! Command set (data[0]); 0 for an empty frame.
  std::uint8_t cmd_set() const { return data.empty() ? 0 : data[0]; }
  //! Command id (data[1]); 0 when absent.
  std::uint8_t cmd_id() const { return data.size() < 2 ? 0 : data[1]; }
  //! Command payload (after set/id).
  std::span<const std::uint8_t> payload() const {
    return data.size() < 2 ? std::span<const std::uint8_t>{} : data.subspan(2);
  }
};

class FrameParser {
 public:
  //! `max_frame_size` is the largest LEN accepted (at most kMaxFrameSize).
  explicit FrameParser(std::size_t max_frame_size = kMaxFrameSize);

  //! Installs (or with nullptr removes) the key for encrypted frames; not owned.
  void set_cipher(const AesEcb* cipher) { cipher_ = cipher; }

  //! Parses `bytes`, calling on_frame(const FrameView&) for each accepted frame.
  template <typename OnFrame>
  void feed(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) {
    counters_.bytes += bytes.size();
    FrameView view;
    for (;;) {
      while (evaluate(view)) on_frame(static_cast<const FrameView&>(view));
      if (bytes.empty()) return;
      bytes = bytes.subspan(append(bytes));
    }
  }

  //! Counters since construction or reset().
  const ParserCounters& counters() const { return counters_; }
  //! Drops buffered bytes and clears the counters.
  void reset();
  //! Drops buffered bytes only (e.g. after the link was reopened).
  void discard_buffer();
  //! Bytes buffered for an incomplete candidate.
  std::size_t buffered() const { return len_; }

 private:
  bool evaluate(FrameView& view);
  std::size_t append(std::span<const std::uint8_t> bytes);
  void drop_front(std::size_t count);
  void reject(Rejection reason, std::size_t drop);
  bool check_header(std::size_t& frame_len);

  std::size_t max_frame_size_;
  const AesEcb* cipher_ = nullptr;
  std::array<std::uint8_t, kMaxFrameSize> buf_{};   // candidate at buf_[0]
  std::array<std::uint8_t, kMaxDataSize> plain_{};  // decrypted data
  std::size_t len_ = 0;                             // bytes in buf_
  std::size_t want_ = kHeaderSize;                  // bytes the current candidate needs
  std::size_t consumed_ = 0;  // frame emitted last evaluate(), dropped on the next
  ParserCounters counters_;
};

}  // namespace firmware_bridge::dji
