#include "firmware_bridge/transport/can_bus.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "firmware_bridge/transport/file_descriptor.hpp"
#include "firmware_bridge/transport/udp_endpoint.hpp"
#include "firmware_bridge/transport/uri.hpp"

namespace firmware_bridge::transport {

void CanBus::count_malformed(std::string_view reason) {
  ++stats_.malformed;
  ++stats_.malformed_by_reason[std::string(reason)];
}

bool CanBus::passes(const CanFrame& frame) const {
  if (filters_.empty()) return true;
  for (const auto& f : filters_) {
    if (f.extended == frame.extended && (frame.id & f.mask) == (f.id & f.mask)) return true;
  }
  return false;
}

namespace {

// ---- SocketCAN ---------------------------------------------------------------------------

class SocketCanBus final : public CanBus {
 public:
  explicit SocketCanBus(const std::string& interface) : interface_(interface) {
    fd_.reset(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
    if (!fd_) {
      throw errno_error("socketcan:" + interface +
                        ": socket(PF_CAN, SOCK_RAW, CAN_RAW) failed; the kernel needs the can and "
                        "can-raw modules (CONFIG_CAN, CONFIG_CAN_RAW)");
    }
    ifreq request{};
    std::strncpy(request.ifr_name, interface.c_str(), IFNAMSIZ - 1);
    if (::ioctl(fd_.get(), SIOCGIFINDEX, &request) < 0) {
      throw errno_error("socketcan:" + interface +
                        ": no such CAN interface (for a virtual one: "
                        "ip link add dev " +
                        interface + " type vcan && ip link set up " + interface + ")");
    }
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = request.ifr_ifindex;
    if (::bind(fd_.get(), reinterpret_cast<sockaddr*>(&address), sizeof address) < 0) {
      throw errno_error("bind socketcan:" + interface);
    }
  }

  bool send(const CanFrame& frame) override {
    if (!is_valid(frame)) {
      ++stats_.send_failures;
      return false;
    }
    const auto wire = encode_can_frame(frame);
    const ssize_t n = ::write(fd_.get(), wire.data(), wire.size());
    if (n != static_cast<ssize_t>(wire.size())) {
      ++stats_.send_failures;
      return false;
    }
    ++stats_.frames_sent;
    return true;
  }

  std::optional<CanFrame> receive() override {
    std::array<std::uint8_t, sizeof(can_frame)> wire{};
    for (;;) {
      const ssize_t n = ::read(fd_.get(), wire.data(), wire.size());
      if (n < 0) return std::nullopt;
      CanDecodeError error{};
      auto frame = decode_can_frame(std::span(wire.data(), static_cast<std::size_t>(n)), &error);
      if (!frame) {
        count_malformed(to_string(error));
        continue;
      }
      ++stats_.frames_received;
      return frame;  // the kernel applied the filters
    }
  }

  void set_filters(const std::vector<CanFilter>& filters) override {
    filters_ = filters;
    std::vector<can_filter> kernel;
    for (const auto& f : filters) {
      can_filter k{};
      k.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u);
      // Including the EFF flag in the mask makes the kernel match the frame format too.
      k.can_mask = (f.mask & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK)) | CAN_EFF_FLAG;
      kernel.push_back(k);
    }
    // An empty filter list means "everything", which for the kernel is one all-pass filter.
    if (kernel.empty()) kernel.push_back(can_filter{0, 0});
    if (::setsockopt(fd_.get(), SOL_CAN_RAW, CAN_RAW_FILTER, kernel.data(),
                     static_cast<socklen_t>(kernel.size() * sizeof(can_filter))) < 0) {
      throw errno_error("setsockopt(CAN_RAW_FILTER) on socketcan:" + interface_);
    }
  }

  int fd() const override { return fd_.get(); }
  std::string describe() const override { return "socketcan:" + interface_; }

 private:
  std::string interface_;
  FileDescriptor fd_;
};

// ---- CAN over UDP ------------------------------------------------------------------------

// Shared by node and hub: decoding, filtering and counting of datagrams.
class UdpCanBase : public CanBus {
 public:
  explicit UdpCanBase(const UdpAddress& bind_address) : socket_(bind_address) {}
  int fd() const override { return socket_.fd(); }
  void set_filters(const std::vector<CanFilter>& filters) override { filters_ = filters; }

 protected:
  // Next well-formed frame from anyone; `from` gets the sender.
  std::optional<CanFrame> next_frame(UdpAddress& from) {
    std::array<std::uint8_t, 64> buffer{};
    for (;;) {
      const auto n = socket_.receive(buffer, &from);
      if (!n) return std::nullopt;
      on_datagram(from);
      if (*n == 0) continue;  // an announcement, not a frame
      CanDecodeError error{};
      const auto frame =
          decode_can_frame(std::span(buffer.data(), std::min(*n, buffer.size())), &error);
      if (!frame || *n > buffer.size()) {
        count_malformed(frame ? "wrong_size" : to_string(error));
        continue;
      }
      ++stats_.frames_received;
      if (!passes(*frame)) {
        ++stats_.frames_filtered;
        continue;
      }
      return frame;
    }
  }
  virtual void on_datagram(const UdpAddress&) {}

  bool send_wire(const UdpAddress& to, const CanFrame& frame) {
    const auto wire = encode_can_frame(frame);
    return socket_.send_to(to, wire);
  }

  UdpEndpoint socket_;
};

class UdpCanNode final : public UdpCanBase {
 public:
  explicit UdpCanNode(const UdpAddress& hub) : UdpCanBase(UdpAddress{"127.0.0.1", 0}), hub_(hub) {
    announce();
  }

  bool send(const CanFrame& frame) override {
    if (!is_valid(frame) || !send_wire(hub_, frame)) {
      ++stats_.send_failures;
      announce_pending_ = true;
      return false;
    }
    ++stats_.frames_sent;
    return true;
  }

  std::optional<CanFrame> receive() override {
    // A hub that started after us has not heard our announcement yet.
    if (announce_pending_) announce();
    UdpAddress from;
    return next_frame(from);
  }

  std::string describe() const override { return "udp:" + hub_.to_string(); }

 private:
  void announce() { announce_pending_ = !socket_.send_to(hub_, {}); }
  UdpAddress hub_;
  bool announce_pending_ = true;
};

class UdpCanHub final : public UdpCanBase {
 public:
  explicit UdpCanHub(const UdpAddress& address) : UdpCanBase(address) {}

  bool send(const CanFrame& frame) override {
    if (!is_valid(frame)) {
      ++stats_.send_failures;
      return false;
    }
    for (const auto& node : nodes_) send_wire(node, frame);
    ++stats_.frames_sent;
    return true;
  }

  std::optional<CanFrame> receive() override {
    UdpAddress from;
    auto frame = next_frame(from);
    // A bus: every node hears every frame, not only the hub's owner.
    if (frame) {
      for (const auto& node : nodes_) {
        if (!(node == from)) send_wire(node, *frame);
      }
    }
    return frame;
  }

  std::string describe() const override { return "udp-hub:" + socket_.local_address().to_string(); }

 private:
  void on_datagram(const UdpAddress& from) override {
    for (const auto& node : nodes_) {
      if (node == from) return;
    }
    nodes_.push_back(from);
  }
  std::vector<UdpAddress> nodes_;
};

}  // namespace

std::unique_ptr<CanBus> open_can_bus(std::string_view address) {
  const DeviceUri uri = parse_device_uri(address);
  switch (uri.scheme) {
    case UriScheme::socketcan:
      return std::make_unique<SocketCanBus>(uri.path);
    case UriScheme::udp:
      return std::make_unique<UdpCanNode>(UdpAddress{uri.host, uri.port});
    case UriScheme::udp_hub:
      return std::make_unique<UdpCanHub>(UdpAddress{uri.host, uri.port});
    default:
      throw UriError("CAN bus address '" + std::string(address) +
                     "': expected socketcan:IFNAME, udp:HOST:PORT or udp-hub:HOST:PORT");
  }
}

bool socketcan_available(std::string* why) {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    if (why) {
      *why = std::string("socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: ") + std::strerror(errno) +
             " (this kernel lacks CONFIG_CAN / CONFIG_CAN_RAW)";
    }
    return false;
  }
  ::close(fd);
  return true;
}

}  // namespace firmware_bridge::transport
