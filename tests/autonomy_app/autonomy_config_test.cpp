// The autonomy's configuration: the flight controller's baud rate and the
// control period are optional (the N1's parameters and the driver's period
// apply), and a configured control period is range-checked.
#include "autonomy/app/autonomy_config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace autonomy::app {
namespace {

namespace fs = std::filesystem;

fs::path write_config(const std::string& name, const std::string& extra,
                      const std::string& mission = "landing") {
  const fs::path file =
      fs::temp_directory_path() / ("hilrig_" + name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "vehicle: mav1\nmodels: " << HILRIG_TEST_SOURCE_DIR << "/models\n"
                      << "flight_controller: {device: /dev/null, app_id: 1, app_key: " +
                             std::string(64, 'a') + extra.substr(0, extra.find('\n')) + "}\n"
                      << "field: {latitude_deg: 24.4539, longitude_deg: 54.3773}\n"
                      << "mission: " << mission << "\n"
                      << extra.substr(extra.find('\n') + 1);
  return file;
}

TEST(AutonomyConfig, BaudAndControlPeriodDefaultToTheParameters) {
  const auto file = write_config("defaults", "\n");
  const auto c = AutonomyConfig::load(file);
  EXPECT_FALSE(c.fc_baud);
  EXPECT_FALSE(c.control_period_s);
  fs::remove(file);
}

TEST(AutonomyConfig, BaudAndControlPeriodWhenConfigured) {
  const auto file = write_config("set", ", baud: 115200\ncontrol_period_s: 0.01\n");
  const auto c = AutonomyConfig::load(file);
  EXPECT_EQ(c.fc_baud, 115200u);
  EXPECT_EQ(c.control_period_s, 0.01);
  fs::remove(file);
  const auto bad = write_config("bad", "\ncontrol_period_s: 0\n");
  EXPECT_THROW(AutonomyConfig::load(bad), firmware_bridge::params::ParameterError);
  fs::remove(bad);
}

TEST(AutonomyConfig, TheTreasureHuntNeedsThePayloadNodeAndThePickingCamera) {
  const std::string devices =
      "payload_node: {bus: udp:127.0.0.1:29536}\n"
      "picking_camera: {name: picking_colour, uri: \"stream://unix:/tmp/picking.sock\"}\n";
  const auto good = write_config("hunt", "\n" + devices, "treasure_hunt");
  const auto c = AutonomyConfig::load(good);
  EXPECT_EQ(c.mission, "treasure_hunt");
  ASSERT_TRUE(c.picking_camera);
  EXPECT_EQ(c.picking_camera->name, "picking_colour");
  fs::remove(good);
  const auto no_camera =
      write_config("hunt_nocam", "\npayload_node: {bus: udp:127.0.0.1:29536}\n", "treasure_hunt");
  try {
    AutonomyConfig::load(no_camera);
    ADD_FAILURE() << "a treasure hunt without the picking camera was accepted";
  } catch (const firmware_bridge::params::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("picking_camera"), std::string::npos) << e.what();
  }
  fs::remove(no_camera);
}

}  // namespace
}  // namespace autonomy::app
