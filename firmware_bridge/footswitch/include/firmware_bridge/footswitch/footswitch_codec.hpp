#pragma once
// Foot-switch bridge protocol: the Arduino Nano that reads the landing MAV's
// eight foot micro switches and reports them over USB serial (115200 8N1).
// Our own protocol; reference: docs/protocols/foot-switch-bridge.md.
//
// Frame (6 bytes), sent at 50 Hz and at once on every change of a switch:
//
//   | off | size | field     | meaning                                               |
//   |-----|------|-----------|-------------------------------------------------------|
//   | 0   | 1    | start     | 0xA5                                                  |
//   | 1   | 1    | length    | payload bytes that follow before the checksum: 3      |
//   | 2   | 1    | sequence  | +1 per frame, wraps 255 -> 0                          |
//   | 3   | 1    | switches  | bit i set = switch i closed (foot i touching)         |
//   | 4   | 1    | reason    | 0 periodic, 1 change of a switch                      |
//   | 5   | 1    | checksum  | CRC-8 (poly 0x07, init 0x00) over bytes 1..4          |
//
// The decoder resynchronises on the start byte: on a bad length or checksum it
// drops the start byte and searches again from the byte after it, so a frame
// that follows corrupt bytes is never lost. Sequence gaps are counted as lost
// frames.

#include <array>
#include <cstdint>
#include <optional>
#include <span>

namespace firmware_bridge::footswitch {

inline constexpr std::uint8_t kStartByte = 0xA5;
inline constexpr std::uint8_t kPayloadLength = 3;
inline constexpr std::size_t kFrameSize = 6;

//! Why a frame was sent.
enum class Reason : std::uint8_t { kPeriodic = 0, kChange = 1 };

//! One report of the bridge.
struct SwitchReport {
  std::uint8_t sequence = 0;          //!< frame counter
  std::uint8_t switches = 0;          //!< bit i = switch i closed
  Reason reason = Reason::kPeriodic;  //!< periodic or on change

  //! True if switch `i` (0..7) is closed.
  bool closed(int i) const { return (switches >> i) & 1U; }
  friend bool operator==(const SwitchReport&, const SwitchReport&) = default;
};

//! CRC-8, polynomial x^8 + x^2 + x + 1 (0x07), initial value 0, no reflection.
std::uint8_t crc8(std::span<const std::uint8_t> bytes);

//! The 6-byte frame of a report.
std::array<std::uint8_t, kFrameSize> encode(const SwitchReport& r);

//! Counters of the decoder; bad input is counted, never thrown.
struct DecoderCounters {
  std::uint64_t frames = 0;         //!< good frames
  std::uint64_t bad_checksum = 0;   //!< frames dropped for their CRC
  std::uint64_t bad_length = 0;     //!< start bytes followed by a wrong length
  std::uint64_t bad_reason = 0;     //!< good CRC but unknown reason code
  std::uint64_t skipped_bytes = 0;  //!< bytes discarded while searching for a start byte
  std::uint64_t lost_frames = 0;    //!< sequence numbers missing between good frames
};

//! Byte-fed decoder with resynchronisation; no I/O, no clock.
class Decoder {
 public:
  //! Feeds one byte; returns a report when a frame completes.
  std::optional<SwitchReport> push(std::uint8_t byte);
  const DecoderCounters& counters() const { return counters_; }

 private:
  //! Drops the current start byte and rescans the bytes after it.
  std::optional<SwitchReport> resync();
  std::optional<SwitchReport> check_frame();

  std::array<std::uint8_t, kFrameSize> buf_{};
  std::size_t len_ = 0;
  std::optional<std::uint8_t> last_sequence_;
  DecoderCounters counters_;
};

}  // namespace firmware_bridge::footswitch
