#include "firmware_bridge/camera/stream_socket.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace firmware_bridge::camera {

using transport::errno_error;
using transport::UriScheme;

namespace {

sockaddr_in inet_address(const DeviceUri& a) {
  sockaddr_in out{};
  out.sin_family = AF_INET;
  out.sin_port = htons(a.port);
  if (::inet_pton(AF_INET, a.host.c_str(), &out.sin_addr) != 1) {
    throw std::invalid_argument("stream address '" + to_string(a) +
                                "': expected a numeric IPv4 host");
  }
  return out;
}

sockaddr_un unix_address(const DeviceUri& a) {
  sockaddr_un out{};
  out.sun_family = AF_UNIX;
  if (a.path.empty() || a.path.size() >= sizeof out.sun_path) {
    throw std::invalid_argument("unix socket path '" + a.path + "': expected 1 to " +
                                std::to_string(sizeof out.sun_path - 1) + " characters");
  }
  std::memcpy(out.sun_path, a.path.c_str(), a.path.size() + 1);
  return out;
}

void require_stream_scheme(const DeviceUri& a) {
  if (a.scheme != UriScheme::tcp && a.scheme != UriScheme::unix_socket) {
    throw std::invalid_argument("stream address '" + to_string(a) +
                                "': expected tcp:HOST:PORT or unix:PATH");
  }
}

}  // namespace

std::string to_string(const DeviceUri& a) {
  if (a.scheme == UriScheme::unix_socket) return "unix:" + a.path;
  return std::string(transport::scheme_name(a.scheme)) + ":" + transport::host_port(a.host, a.port);
}

FileDescriptor listen_stream(const DeviceUri& address, int backlog) {
  require_stream_scheme(address);
  const bool is_unix = address.scheme == UriScheme::unix_socket;
  FileDescriptor fd(
      ::socket(is_unix ? AF_UNIX : AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!fd) throw errno_error("socket for " + to_string(address));
  int rc;
  if (is_unix) {
    const sockaddr_un a = unix_address(address);
    ::unlink(address.path.c_str());  // a stale file from an earlier run would make bind fail
    rc = ::bind(fd.get(), reinterpret_cast<const sockaddr*>(&a), sizeof a);
  } else {
    const int one = 1;
    ::setsockopt(fd.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    const sockaddr_in a = inet_address(address);
    rc = ::bind(fd.get(), reinterpret_cast<const sockaddr*>(&a), sizeof a);
  }
  if (rc < 0) throw errno_error("bind " + to_string(address));
  if (::listen(fd.get(), backlog) < 0) throw errno_error("listen " + to_string(address));
  return fd;
}

FileDescriptor accept_stream(int listen_fd) {
  for (;;) {
    const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd >= 0) {
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one,
                   sizeof one);  // fails harmlessly on unix sockets
      return FileDescriptor(fd);
    }
    if (errno == EINTR || errno == ECONNABORTED) continue;
    return FileDescriptor();
  }
}

FileDescriptor connect_stream(const DeviceUri& address) {
  require_stream_scheme(address);
  const bool is_unix = address.scheme == UriScheme::unix_socket;
  FileDescriptor fd(::socket(is_unix ? AF_UNIX : AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!fd) throw errno_error("socket for " + to_string(address));
  int rc;
  if (is_unix) {
    const sockaddr_un a = unix_address(address);
    rc = ::connect(fd.get(), reinterpret_cast<const sockaddr*>(&a), sizeof a);
  } else {
    const sockaddr_in a = inet_address(address);
    rc = ::connect(fd.get(), reinterpret_cast<const sockaddr*>(&a), sizeof a);
  }
  if (rc < 0) throw errno_error("connect " + to_string(address));
  transport::set_non_blocking(fd.get());
  return fd;
}

DeviceUri bound_address(int listen_fd, const DeviceUri& requested) {
  DeviceUri out = requested;
  if (requested.scheme == UriScheme::tcp) {
    sockaddr_in a{};
    socklen_t length = sizeof a;
    if (::getsockname(listen_fd, reinterpret_cast<sockaddr*>(&a), &length) == 0)
      out.port = ntohs(a.sin_port);
  }
  return out;
}

void set_send_buffer(int fd, int bytes) {
  if (::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &bytes, sizeof bytes) < 0)
    throw errno_error("setsockopt SO_SNDBUF");
}

IoResult write_some(int fd, std::span<const std::uint8_t> bytes) {
  IoResult r;
  while (r.bytes < bytes.size()) {
    const ssize_t n = ::send(fd, bytes.data() + r.bytes, bytes.size() - r.bytes, MSG_NOSIGNAL);
    if (n > 0) {
      r.bytes += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    r.closed = true;
    r.error = errno;
    break;
  }
  return r;
}

IoResult read_some(int fd, std::span<std::uint8_t> buffer) {
  IoResult r;
  for (;;) {
    const ssize_t n = ::recv(fd, buffer.data(), buffer.size(), 0);
    if (n > 0) {
      r.bytes = static_cast<std::size_t>(n);
    } else if (n == 0) {
      r.closed = true;
    } else if (errno == EINTR) {
      continue;
    } else if (errno != EAGAIN && errno != EWOULDBLOCK) {
      r.closed = true;
      r.error = errno;
    }
    return r;
  }
}

}  // namespace firmware_bridge::camera
