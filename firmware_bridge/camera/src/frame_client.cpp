#include "firmware_bridge/camera/frame_client.hpp"

#include <poll.h>

#include <algorithm>
#include <system_error>

namespace firmware_bridge::camera {

FrameClient::FrameClient(const DeviceUri& address, FrameClientOptions options)
    : address_(address),
      options_(options),
      decoder_(options.max_payload_bytes),
      chunk_(options.read_chunk_bytes) {}

void FrameClient::try_connect() {
  const auto now = Clock::now();
  if (fd_ || now < next_attempt_) return;
  next_attempt_ = now + options_.reconnect_interval;
  try {
    fd_ = connect_stream(address_);
    decoder_.reset_stream();
    ++stats_.connects;
  } catch (const std::system_error&) {
    ++stats_.connect_failures;  // not there (yet): try again after the interval
  }
}

void FrameClient::disconnect() {
  fd_.reset();
  // Frames that arrived before the hang-up are still delivered (a camera that
  // sends and goes away loses nothing); a partial one is dropped when the next
  // connection starts (try_connect resets the decoder).
  ++stats_.disconnects;
  next_attempt_ = Clock::now() + options_.reconnect_interval;
}

bool FrameClient::read_available() {
  for (;;) {
    const IoResult r = read_some(fd_.get(), chunk_);
    if (r.bytes > 0) decoder_.feed(std::span(chunk_).first(r.bytes));
    if (r.closed) {
      disconnect();
      return false;
    }
    if (r.bytes < chunk_.size()) return true;
  }
}

bool FrameClient::next(Frame& out, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (decoder_.pop(out)) return true;
    try_connect();
    const auto now = Clock::now();
    // Even with no time left, what the socket already holds is read (a zero
    // timeout means "without waiting", not "without reading").
    const auto left = now >= deadline
                          ? std::chrono::milliseconds(0)
                          : std::chrono::ceil<std::chrono::milliseconds>(deadline - now);
    if (!fd_) {
      if (left.count() == 0) return false;
      // Sleep until the next connection attempt or the deadline.
      const auto wait = std::min(
          left, std::chrono::duration_cast<std::chrono::milliseconds>(next_attempt_ - now) +
                    std::chrono::milliseconds(1));
      ::poll(nullptr, 0, static_cast<int>(std::max<std::int64_t>(wait.count(), 0)));
      continue;
    }
    pollfd p{fd_.get(), POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) > 0) {
      read_available();
      continue;
    }
    if (Clock::now() >= deadline) return false;
  }
}

bool FrameClient::latest(Frame& out, std::chrono::milliseconds timeout) {
  if (!next(out, timeout)) return false;
  if (fd_) read_available();
  Frame newer;
  while (decoder_.pop(newer)) {
    ++stats_.frames_skipped;
    std::swap(out, newer);
  }
  return true;
}

}  // namespace firmware_bridge::camera
