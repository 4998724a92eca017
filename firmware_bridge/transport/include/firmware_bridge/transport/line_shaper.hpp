#pragma once
// Shapes a byte stream the way a UART line and fault injection do: each byte
// takes 10 bit times on the line (8N1), bytes leave back to back no earlier
// than their release time, and faults may drop, corrupt or delay them. Pure:
// time comes from the caller, so the same shaper serves wall-clock and
// simulated-time runs.

#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <span>

namespace firmware_bridge::transport {

using ShaperClock = std::chrono::steady_clock;
//! A simulated time [ns] on the shaper's clock: a rig on simulated time passes
//! these as "now" (the shaper only compares and subtracts them).
inline ShaperClock::time_point sim_time_point(std::int64_t t_ns) {
  return ShaperClock::time_point(std::chrono::nanoseconds(t_ns));
}

//! Faults applied to bytes as they enter the line.
struct LinkFaults {
  double byte_loss_probability = 0.0;        //!< each byte dropped with this probability [0, 1]
  double byte_corruption_probability = 0.0;  //!< each byte gets one random bit flipped [0, 1]
  std::chrono::nanoseconds latency{0};       //!< added delay before a byte may leave
};

struct LineShaperStats {
  std::uint64_t bytes_in = 0;
  std::uint64_t bytes_out = 0;
  std::uint64_t bytes_lost = 0;       //!< dropped by the loss fault
  std::uint64_t bytes_corrupted = 0;  //!< altered by the corruption fault
};

class LineShaper {
 public:
  //! `baud_rate` 0 means no rate limit. `seed` drives the fault draws.
  LineShaper(std::uint32_t baud_rate, std::uint64_t seed);

  //! Throws std::invalid_argument for probabilities outside [0, 1] or negative latency.
  void set_faults(const LinkFaults& faults);
  const LinkFaults& faults() const { return faults_; }

  //! Bytes entering the line at `now`.
  void push(std::span<const std::uint8_t> bytes, ShaperClock::time_point now);
  //! Moves the bytes that have left the line by `now` into `out`; returns the count.
  std::size_t pop(ShaperClock::time_point now, std::span<std::uint8_t> out);
  //! When the next byte leaves the line, if any is queued.
  std::optional<ShaperClock::time_point> next_departure() const;
  std::size_t queued() const { return queue_.size(); }
  //! Drops everything queued (a disconnect).
  void clear() { queue_.clear(); }

  //! Time one byte occupies the line (10 bit times), zero when unlimited.
  std::chrono::nanoseconds byte_time() const { return byte_time_; }
  const LineShaperStats& stats() const { return stats_; }

 private:
  struct QueuedByte {
    ShaperClock::time_point release;
    std::uint8_t value;
  };
  ShaperClock::time_point departure_of(const QueuedByte& b) const;

  std::chrono::nanoseconds byte_time_;
  LinkFaults faults_;
  std::mt19937_64 rng_;
  std::deque<QueuedByte> queue_;
  ShaperClock::time_point line_free_at_{};
  LineShaperStats stats_;
};

}  // namespace firmware_bridge::transport
