// libFuzzer target: the autonomy's frame stream client over a real Unix
// socket. A listening socket stands for the rig's camera server; per input the
// client connects, the server writes the input's bytes (after the first, which
// chooses the client's read size) and hangs up. The client must deliver
// exactly the frames a decoder fed the same bytes at once decodes, in order,
// and notice the hang-up. Header CRCs are kept right by the custom mutator.
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>

#include "firmware_bridge/camera/frame_client.hpp"
#include "firmware_bridge/camera/stream_socket.hpp"
#include "header_repair.hpp"

namespace camera = firmware_bridge::camera;

namespace {

constexpr std::size_t kLimit = 64 * 1024;

struct Server {
  camera::DeviceUri address = firmware_bridge::transport::parse_device_uri(
      "unix:/tmp/hilrig-fuzz-client-" + std::to_string(::getpid()) + ".sock");
  camera::FileDescriptor listener = camera::listen_stream(address);
  ~Server() { ::unlink(address.path.c_str()); }
};

void write_all(int fd, std::span<const std::uint8_t> bytes) {
  while (!bytes.empty()) {
    const auto r = camera::write_some(fd, bytes);
    if (r.closed) std::abort();  // the client does not hang up first
    bytes = bytes.subspan(r.bytes);
  }
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int) {
  return camera_fuzz::mutate_and_repair(data, size, max_size);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static Server server;
  const std::span<const std::uint8_t> stream(data + 1, size - 1);
  camera::FrameDecoder reference(kLimit);
  reference.feed(stream);

  camera::FrameClientOptions options;
  options.reconnect_interval = std::chrono::hours(1);  // no second connection
  options.max_payload_bytes = kLimit;
  options.read_chunk_bytes = 1 + data[0] * 16;
  camera::FrameClient client(server.address, options);
  camera::Frame frame;
  if (client.next(frame, std::chrono::milliseconds(0))) std::abort();  // connects; nothing sent
  camera::FileDescriptor peer = camera::accept_stream(server.listener.get());
  if (!peer) std::abort();
  write_all(peer.get(), stream);
  peer.reset();  // the camera goes away

  camera::Frame expected;
  while (client.next(frame, std::chrono::milliseconds(0))) {
    if (!reference.pop(expected) || expected.header != frame.header ||
        expected.payload != frame.payload)
      std::abort();
  }
  if (reference.pop(expected)) std::abort();  // a frame the client lost
  if (client.connected() || client.stats().disconnects != 1) std::abort();
  return 0;
}
