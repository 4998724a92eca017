#include "firmware_bridge/transport/framed_serial_reader.hpp"

namespace firmware_bridge::transport {

FramedSerialReader::FramedSerialReader(SerialPortConfig port, double no_data_timeout_s,
                                       Decode decode)
    : no_data_timeout_s_(no_data_timeout_s), decode_(std::move(decode)), port_(std::move(port)) {}

FramedSerialReader::~FramedSerialReader() {
  detach();
}

void FramedSerialReader::attach(EventLoop& loop) {
  port_.try_open();  // absent now: the port retries on its own once attached
  port_.attach(loop, [this](std::span<const std::uint8_t> b) { on_bytes(b, Clock::now()); });
}

void FramedSerialReader::detach() {
  port_.detach();
}

void FramedSerialReader::on_bytes(std::span<const std::uint8_t> bytes, Clock::time_point now) {
  if (decode_(bytes) > 0) last_frame_time_ = now;
}

bool FramedSerialReader::receiving(Clock::time_point now) const {
  return last_frame_time_ &&
         now - *last_frame_time_ <= std::chrono::duration<double>(no_data_timeout_s_);
}

}  // namespace firmware_bridge::transport
