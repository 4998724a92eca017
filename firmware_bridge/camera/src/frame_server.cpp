#include "firmware_bridge/camera/frame_server.hpp"

#include <poll.h>
#include <sys/epoll.h>

#include <algorithm>

namespace firmware_bridge::camera {

FrameServer::FrameServer(const DeviceUri& address, FrameServerOptions options)
    : requested_(address), options_(options) {
  if (options_.queue_frames == 0) options_.queue_frames = 1;
  start();
}

FrameServer::~FrameServer() {
  detach();
}

void FrameServer::start() {
  if (listener_) return;
  listener_ = listen_stream(requested_);
  address_ = bound_address(listener_.get(), requested_);
  // Keep the port for a restart, so readers reconnect to the same address.
  if (requested_.scheme == transport::UriScheme::tcp) requested_.port = address_.port;
  if (loop_ && plugged_in_)
    loop_->add_fd(listener_.get(), EPOLLIN, [this](std::uint32_t) { service(); });
}

void FrameServer::stop() {
  while (!readers_.empty()) close_reader(readers_.size() - 1);
  if (listener_ && loop_ && plugged_in_) loop_->remove_fd(listener_.get());
  listener_.reset();
}

// The listener leaves the event loop while unplugged: a reader waiting in its
// backlog would keep it readable and the loop spinning.
void FrameServer::unplug() {
  while (!readers_.empty()) close_reader(readers_.size() - 1);
  if (plugged_in_ && listener_ && loop_) loop_->remove_fd(listener_.get());
  plugged_in_ = false;
}

void FrameServer::plug_in() {
  if (plugged_in_) return;
  plugged_in_ = true;
  if (listener_ && loop_)
    loop_->add_fd(listener_.get(), EPOLLIN, [this](std::uint32_t) { service(); });
  accept_readers();
}

void FrameServer::attach(transport::EventLoop& loop) {
  detach();
  loop_ = &loop;
  if (listener_ && plugged_in_)
    loop_->add_fd(listener_.get(), EPOLLIN, [this](std::uint32_t) { service(); });
  for (auto& r : readers_) {
    r->watching_out = false;
    loop_->add_fd(r->fd.get(), EPOLLIN, [this](std::uint32_t) { service(); });
    update_watch(*r);
  }
}

void FrameServer::detach() {
  if (!loop_) return;
  if (listener_ && plugged_in_) loop_->remove_fd(listener_.get());
  for (auto& r : readers_) loop_->remove_fd(r->fd.get());
  loop_ = nullptr;
}

std::size_t FrameServer::queued_frames() const {
  std::size_t n = 0;
  for (const auto& r : readers_) n += r->queue.size();
  return n;
}

void FrameServer::accept_readers() {
  if (!listener_ || !plugged_in_) return;
  for (;;) {
    FileDescriptor fd = accept_stream(listener_.get());
    if (!fd) return;
    if (readers_.size() >= options_.max_readers) {
      ++stats_.readers_refused;
      continue;  // closing fd refuses the reader
    }
    set_send_buffer(fd.get(), options_.send_buffer_bytes);
    auto reader = std::make_unique<Reader>();
    reader->fd = std::move(fd);
    if (loop_) loop_->add_fd(reader->fd.get(), EPOLLIN, [this](std::uint32_t) { service(); });
    readers_.push_back(std::move(reader));
    ++stats_.readers_accepted;
  }
}

void FrameServer::update_watch(Reader& reader) {
  if (!loop_) return;
  const bool want = !reader.queue.empty();
  if (want == reader.watching_out) return;
  loop_->modify_fd(reader.fd.get(), want ? (EPOLLIN | EPOLLOUT) : EPOLLIN);
  reader.watching_out = want;
}

bool FrameServer::flush(Reader& reader) {
  while (!reader.queue.empty()) {
    Pending& p = reader.queue.front();
    const std::size_t total = kFrameHeaderSize + p.payload->size();
    while (reader.offset < total) {
      IoResult r;
      if (reader.offset < kFrameHeaderSize) {
        r = write_some(reader.fd.get(), std::span(p.header).subspan(reader.offset));
      } else {
        r = write_some(reader.fd.get(),
                       std::span(*p.payload).subspan(reader.offset - kFrameHeaderSize));
      }
      if (r.closed) return false;
      reader.offset += r.bytes;
      if (r.bytes == 0) {
        update_watch(reader);
        return true;  // the socket is full; continue when it drains
      }
    }
    reader.queue.pop_front();
    reader.offset = 0;
    ++stats_.frames_sent;
  }
  update_watch(reader);
  return true;
}

void FrameServer::close_reader(std::size_t index) {
  Reader& r = *readers_[index];
  if (loop_) loop_->remove_fd(r.fd.get());
  readers_.erase(readers_.begin() + static_cast<std::ptrdiff_t>(index));
  ++stats_.readers_closed;
}

void FrameServer::drop_closed() {
  for (std::size_t i = readers_.size(); i-- > 0;) {
    Reader& r = *readers_[i];
    // Readers send nothing; readable means data to discard or a hang-up.
    std::uint8_t sink[256];
    bool gone = false;
    for (;;) {
      const IoResult in = read_some(r.fd.get(), sink);
      if (in.closed) gone = true;
      if (in.closed || in.bytes == 0) break;
    }
    if (gone || !flush(r)) close_reader(i);
  }
}

void FrameServer::service() {
  accept_readers();
  drop_closed();
}

void FrameServer::poll(std::chrono::milliseconds timeout) {
  std::vector<pollfd> fds;
  if (listener_ && plugged_in_) fds.push_back({listener_.get(), POLLIN, 0});
  for (const auto& r : readers_) {
    fds.push_back({r->fd.get(), static_cast<short>(POLLIN | (r->queue.empty() ? 0 : POLLOUT)), 0});
  }
  if (!fds.empty()) ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
  service();
}

bool FrameServer::publish(FrameHeader header, std::span<const std::uint8_t> payload) {
  ++stats_.frames_published;
  accept_readers();
  if (readers_.empty()) {
    ++stats_.frames_unread;
    return true;
  }
  header.payload_size = static_cast<std::uint32_t>(payload.size());
  auto shared = std::make_shared<const std::vector<std::uint8_t>>(payload.begin(), payload.end());
  for (auto& r : readers_) {
    if (options_.mode == DeliveryMode::realtime && r->queue.size() >= options_.queue_frames) {
      // Drop the oldest frame that has not started; the one in progress must finish.
      const std::size_t oldest = r->offset > 0 ? 1 : 0;
      if (oldest < r->queue.size()) {
        r->queue.erase(r->queue.begin() + static_cast<std::ptrdiff_t>(oldest));
        ++r->dropped;
        ++stats_.frames_dropped;
      }
    }
    FrameHeader h = header;
    h.sender_dropped = r->dropped;
    r->queue.push_back({encode_header(h), shared, h});
  }
  service();
  if (options_.mode == DeliveryMode::realtime) return true;
  // Lockstep: every reader gets all of it before the rig moves on.
  const auto deadline = std::chrono::steady_clock::now() + options_.lockstep_timeout;
  while (queued_frames() > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      ++stats_.lockstep_timeouts;
      return false;
    }
    poll(std::min(left, std::chrono::milliseconds(50)));
  }
  return true;
}

}  // namespace firmware_bridge::camera
