#include "firmware_bridge/transport/uri.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace firmware_bridge::transport {
namespace {

using ::testing::HasSubstr;

std::string error_of(std::string_view text) {
  try {
    parse_device_uri(text);
  } catch (const UriError& e) {
    return e.what();
  }
  return "no error";
}

TEST(DeviceUri, PlainPathIsSerial) {
  const auto uri = parse_device_uri("/dev/ttyUSB0");
  EXPECT_EQ(uri.scheme, UriScheme::serial);
  EXPECT_EQ(uri.path, "/dev/ttyUSB0");
}

TEST(DeviceUri, SerialWithBaudOption) {
  const auto uri = parse_device_uri("serial:/run/rig/devices/mav1/fc?baud=230400");
  EXPECT_EQ(uri.scheme, UriScheme::serial);
  EXPECT_EQ(uri.path, "/run/rig/devices/mav1/fc");
  EXPECT_EQ(uri.option_uint("baud", 0), 230400u);
  EXPECT_EQ(uri.option_uint("other", 7), 7u);
}

TEST(DeviceUri, NetworkSchemes) {
  auto udp = parse_device_uri("udp:127.0.0.1:29536");
  EXPECT_EQ(udp.scheme, UriScheme::udp);
  EXPECT_EQ(udp.host, "127.0.0.1");
  EXPECT_EQ(udp.port, 29536);
  EXPECT_EQ(parse_device_uri("udp-hub:127.0.0.1:1").scheme, UriScheme::udp_hub);
  EXPECT_EQ(parse_device_uri("tcp:localhost:7000").host, "127.0.0.1");
  EXPECT_EQ(parse_device_uri("unix:/tmp/cam.sock").path, "/tmp/cam.sock");
  EXPECT_EQ(parse_device_uri("socketcan:vcan0").path, "vcan0");
}

TEST(DeviceUri, ErrorsSayWhatWasGivenAndWhatWasExpected) {
  EXPECT_THAT(error_of("ttyUSB0"), HasSubstr("'ttyUSB0'"));
  EXPECT_THAT(error_of("ttyUSB0"), HasSubstr("expected a path"));
  EXPECT_THAT(error_of("udp:127.0.0.1"), HasSubstr("expected HOST:PORT"));
  EXPECT_THAT(error_of("udp:127.0.0.1:70000"), HasSubstr("port number 1-65535"));
  EXPECT_THAT(error_of("udp:example.org:80"), HasSubstr("numeric IPv4 host"));
  EXPECT_THAT(error_of("ftp:/x"), HasSubstr("unknown scheme 'ftp'"));
  EXPECT_THAT(error_of("socketcan:an_interface_name_too_long"), HasSubstr("1-15 characters"));
  EXPECT_THAT(error_of("serial:/dev/x?baud"), HasSubstr("key=value"));
  EXPECT_THROW(parse_device_uri("serial:/dev/x?baud=fast").option_uint("baud", 0), UriError);
  EXPECT_THAT(error_of(""), HasSubstr("expected"));
}

}  // namespace
}  // namespace firmware_bridge::transport
