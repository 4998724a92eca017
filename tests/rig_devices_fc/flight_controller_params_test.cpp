// The emulator's model file loads with the spec's values, and bad values are
// reported with the file, line and key.
#include <gtest/gtest.h>

#include <fstream>
#include <numbers>

#include "fc_harness.hpp"

namespace rig::devices::testing {
namespace {

TEST(FcParams, ModelFileHasTheM100Facts) {
  const auto p = model_params();
  EXPECT_EQ(p.firmware_version, 0x03010A00U);
  EXPECT_EQ(p.api_level, 2U);
  EXPECT_EQ(p.serial_number.size(), 10U);
  EXPECT_NEAR(p.max_tilt_rad, 30 * std::numbers::pi / 180, 1e-12);
  EXPECT_EQ(p.default_rates_hz,
            (std::array<unsigned, 12>{100, 100, 100, 100, 100, 100, 0, 50, 50, 10, 1, 0}));
  EXPECT_GT(p.reply_latency_s, 0.0);
}

TEST(FcParams, BadRateIsReportedWithItsKey) {
  const char* src = std::getenv("HILRIG_SOURCE_DIR");
  const std::filesystem::path root = src ? src : HILRIG_TEST_SOURCE_DIR;
  std::ifstream in(root / "models/devices/flight_controller.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("rc_hz: {value: 50");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "rc_hz: {value: 20");
  try {
    FlightControllerParams::load(
        firmware_bridge::params::ParameterNode::load_text(text, "fc.yaml"));
    FAIL() << "20 Hz is not a DJI rate";
  } catch (const firmware_bridge::params::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("rc_hz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fc.yaml:"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rig::devices::testing
