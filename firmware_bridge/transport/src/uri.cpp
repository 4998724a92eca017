#include "firmware_bridge/transport/uri.hpp"

#include <arpa/inet.h>

#include <array>
#include <charconv>

namespace firmware_bridge::transport {
namespace {

constexpr std::string_view kExpected =
    "expected a path (/dev/ttyX), serial:PATH, socketcan:IFNAME, udp:HOST:PORT, "
    "udp-hub:HOST:PORT, tcp:HOST:PORT or unix:PATH";

[[noreturn]] void reject(std::string_view text, std::string_view why) {
  throw UriError("device address '" + std::string(text) + "': " + std::string(why));
}

std::uint16_t parse_port(std::string_view text, std::string_view port) {
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || value == 0 ||
      value > 65535) {
    reject(text,
           "expected a port number 1-65535 after the last ':', got '" + std::string(port) + "'");
  }
  return static_cast<std::uint16_t>(value);
}

void parse_host_port(std::string_view text, std::string_view rest, DeviceUri& uri) {
  const auto colon = rest.rfind(':');
  if (colon == std::string_view::npos) reject(text, "expected HOST:PORT");
  uri.host = std::string(rest.substr(0, colon));
  if (uri.host == "localhost") uri.host = "127.0.0.1";
  std::array<unsigned char, 16> scratch{};
  if (::inet_pton(AF_INET, uri.host.c_str(), scratch.data()) != 1) {
    reject(text, "expected a numeric IPv4 host (such as 127.0.0.1), got '" + uri.host + "'");
  }
  uri.port = parse_port(text, rest.substr(colon + 1));
}

void parse_options(std::string_view text, std::string_view query, DeviceUri& uri) {
  while (!query.empty()) {
    const auto amp = query.find('&');
    const std::string_view item = query.substr(0, amp);
    const auto eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      reject(text, "expected options as key=value&key=value, got '" + std::string(item) + "'");
    }
    uri.options[std::string(item.substr(0, eq))] = std::string(item.substr(eq + 1));
    query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
  }
}

}  // namespace

std::uint64_t DeviceUri::option_uint(const std::string& key, std::uint64_t fallback) const {
  const auto it = options.find(key);
  if (it == options.end()) return fallback;
  std::uint64_t value = 0;
  const auto& s = it->second;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
    throw UriError("device option '" + key + "': expected an unsigned integer, got '" + s + "'");
  }
  return value;
}

DeviceUri parse_device_uri(std::string_view text) {
  DeviceUri uri;
  if (text.empty()) reject(text, kExpected);
  std::string_view body = text;
  const auto question = body.find('?');
  if (question != std::string_view::npos) {
    parse_options(text, body.substr(question + 1), uri);
    body = body.substr(0, question);
  }
  if (body.front() == '/') {
    uri.scheme = UriScheme::serial;
    uri.path = std::string(body);
    return uri;
  }
  const auto colon = body.find(':');
  if (colon == std::string_view::npos) reject(text, kExpected);
  const std::string_view scheme = body.substr(0, colon);
  const std::string_view rest = body.substr(colon + 1);
  if (scheme == "serial" || scheme == "unix") {
    if (rest.empty() || rest.front() != '/') reject(text, "expected an absolute path after ':'");
    uri.scheme = scheme == "serial" ? UriScheme::serial : UriScheme::unix_socket;
    uri.path = std::string(rest);
  } else if (scheme == "socketcan") {
    // Linux interface names are at most 15 characters (IFNAMSIZ - 1).
    if (rest.empty() || rest.size() > 15 || rest.find('/') != std::string_view::npos) {
      reject(text, "expected an interface name of 1-15 characters such as can0");
    }
    uri.scheme = UriScheme::socketcan;
    uri.path = std::string(rest);
  } else if (scheme == "udp" || scheme == "udp-hub" || scheme == "tcp") {
    uri.scheme = scheme == "udp"   ? UriScheme::udp
                 : scheme == "tcp" ? UriScheme::tcp
                                   : UriScheme::udp_hub;
    parse_host_port(text, rest, uri);
  } else {
    reject(text, "unknown scheme '" + std::string(scheme) + "'; " + std::string(kExpected));
  }
  return uri;
}

std::string_view scheme_name(UriScheme scheme) {
  switch (scheme) {
    case UriScheme::serial:
      return "serial";
    case UriScheme::socketcan:
      return "socketcan";
    case UriScheme::udp:
      return "udp";
    case UriScheme::udp_hub:
      return "udp-hub";
    case UriScheme::tcp:
      return "tcp";
    case UriScheme::unix_socket:
      return "unix";
  }
  return "?";
}

std::string host_port(const std::string& host, std::uint16_t port) {
  return host + ":" + std::to_string(port);
}

}  // namespace firmware_bridge::transport
