#pragma once
// Device addresses as they appear in configuration files and on command lines.
//
//   /dev/ttyUSB0              a serial device by path (same as serial:/dev/ttyUSB0)
//   serial:/dev/ttyUSB0?baud=230400
//   socketcan:can0            a SocketCAN interface
//   udp:127.0.0.1:29536       a UDP address (host, port)
//   udp-hub:127.0.0.1:29536   the bound end of a CAN-over-UDP bus (the rig side)
//   tcp:127.0.0.1:7000        a TCP address
//   unix:/run/rig/cam0.sock   a Unix-domain socket path
//
// Parsing never guesses: a bad address raises UriError naming what was given
// and what was expected.

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>

namespace firmware_bridge::transport {

//! Thrown for an address that does not parse; what() names the input and the expectation.
class UriError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class UriScheme { serial, socketcan, udp, udp_hub, tcp, unix_socket };

//! A parsed device address.
struct DeviceUri {
  UriScheme scheme = UriScheme::serial;
  std::string path;        //!< device or socket path (serial, unix) or interface name (socketcan)
  std::string host;        //!< numeric host (udp, udp-hub, tcp)
  std::uint16_t port = 0;  //!< port (udp, udp-hub, tcp)
  std::map<std::string, std::string> options;  //!< `?key=value&...`

  //! An option as an unsigned integer, `fallback` when absent; throws UriError when malformed.
  std::uint64_t option_uint(const std::string& key, std::uint64_t fallback) const;
};

//! Parses `text`; throws UriError.
DeviceUri parse_device_uri(std::string_view text);

//! The scheme's name as written in addresses.
std::string_view scheme_name(UriScheme scheme);

//! Formats a host and port as "host:port".
std::string host_port(const std::string& host, std::uint16_t port);

}  // namespace firmware_bridge::transport
