#include "firmware_bridge/transport/line_shaper.hpp"

#include <algorithm>
#include <stdexcept>

namespace firmware_bridge::transport {
namespace {
// 8N1: a start bit, eight data bits and a stop bit per byte.
constexpr std::int64_t kBitsPerByte = 10;
}  // namespace

LineShaper::LineShaper(std::uint32_t baud_rate, std::uint64_t seed)
    : byte_time_(baud_rate == 0 ? 0 : (kBitsPerByte * 1'000'000'000LL + baud_rate / 2) / baud_rate),
      rng_(seed) {}

void LineShaper::set_faults(const LinkFaults& faults) {
  auto check = [](double p, const char* name) {
    if (!(p >= 0.0 && p <= 1.0)) {
      throw std::invalid_argument(std::string("link fault ") + name +
                                  ": expected a probability in [0, 1], got " + std::to_string(p));
    }
  };
  check(faults.byte_loss_probability, "byte_loss_probability");
  check(faults.byte_corruption_probability, "byte_corruption_probability");
  if (faults.latency.count() < 0) throw std::invalid_argument("link fault latency: must be >= 0");
  faults_ = faults;
}

void LineShaper::push(std::span<const std::uint8_t> bytes, ShaperClock::time_point now) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> bit(0, 7);
  const bool faulty = faults_.byte_loss_probability > 0 || faults_.byte_corruption_probability > 0;
  for (std::uint8_t value : bytes) {
    ++stats_.bytes_in;
    if (faulty) {
      if (unit(rng_) < faults_.byte_loss_probability) {
        ++stats_.bytes_lost;
        continue;
      }
      if (unit(rng_) < faults_.byte_corruption_probability) {
        value = static_cast<std::uint8_t>(value ^ (1u << bit(rng_)));
        ++stats_.bytes_corrupted;
      }
    }
    queue_.push_back({now + faults_.latency, value});
  }
}

ShaperClock::time_point LineShaper::departure_of(const QueuedByte& b) const {
  // A byte starts when it is released and the line is free; it has left one byte time later.
  return std::max(b.release, line_free_at_) + byte_time_;
}

std::size_t LineShaper::pop(ShaperClock::time_point now, std::span<std::uint8_t> out) {
  std::size_t count = 0;
  while (count < out.size() && !queue_.empty()) {
    const auto departure = departure_of(queue_.front());
    if (departure > now) break;
    out[count++] = queue_.front().value;
    line_free_at_ = departure;
    queue_.pop_front();
  }
  stats_.bytes_out += count;
  return count;
}

std::optional<ShaperClock::time_point> LineShaper::next_departure() const {
  if (queue_.empty()) return std::nullopt;
  return departure_of(queue_.front());
}

}  // namespace firmware_bridge::transport
