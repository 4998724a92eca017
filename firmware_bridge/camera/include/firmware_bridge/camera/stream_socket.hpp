#pragma once
// Stream sockets (TCP on IPv4, Unix domain) addressed by DeviceUri
// ("tcp:127.0.0.1:7000", "unix:/tmp/cam0.sock"), non-blocking once set up.
// Generic: nothing here knows about frames, so it can move to
// firmware_bridge/transport when a second user appears.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "firmware_bridge/transport/file_descriptor.hpp"
#include "firmware_bridge/transport/uri.hpp"

namespace firmware_bridge::camera {

using transport::DeviceUri;
using transport::FileDescriptor;

//! Binds and listens on a tcp or unix address (a stale socket file is replaced);
//! throws std::system_error naming the address, std::invalid_argument for other schemes.
FileDescriptor listen_stream(const DeviceUri& address, int backlog = 4);
//! Accepts one pending connection as a non-blocking socket; invalid when none is waiting.
FileDescriptor accept_stream(int listen_fd);
//! Connects (loopback connects complete at once) and makes the socket non-blocking;
//! throws std::system_error (ECONNREFUSED, ENOENT ...) naming the address.
FileDescriptor connect_stream(const DeviceUri& address);
//! The address a listening socket is bound to (the real port for tcp port 0).
DeviceUri bound_address(int listen_fd, const DeviceUri& requested);
//! Sets the kernel send buffer size (bounds how much a slow reader can let pile up).
void set_send_buffer(int fd, int bytes);
//! Formats an address as written in configuration ("tcp:127.0.0.1:7000").
std::string to_string(const DeviceUri& address);

//! Result of a non-blocking read or write.
struct IoResult {
  std::size_t bytes = 0;  //!< transferred
  bool closed = false;    //!< peer closed or the socket failed (errno in `error`)
  int error = 0;
};

//! Writes as much as the socket takes now (MSG_NOSIGNAL: a closed peer is an error, not a signal).
IoResult write_some(int fd, std::span<const std::uint8_t> bytes);
//! Reads what is available now.
IoResult read_some(int fd, std::span<std::uint8_t> buffer);

}  // namespace firmware_bridge::camera
