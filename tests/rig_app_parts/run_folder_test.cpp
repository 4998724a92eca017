// The run folder rules (rig/app run_folder.hpp): what counts as a run, what
// --force removes, what a restarted `rig serve` keeps (ports from the earlier
// devices.json, the earlier session under previous/).
#include "rig/app/run_folder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace rig::app {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("hilrig-folder-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void touch(const fs::path& file) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "x\n";
}

TEST(RunFolder, AFolderHoldsARunWithAResultOrARecording) {
  const fs::path dir = fresh("holds");
  EXPECT_FALSE(holds_a_run(dir / "missing"));
  EXPECT_FALSE(holds_a_run(dir));
  EXPECT_FALSE(refuse_reuse(dir, false));
  touch(dir / "run.mcap");  // a run killed before its result
  EXPECT_TRUE(holds_a_run(dir));
  const auto why = refuse_reuse(dir, false);
  ASSERT_TRUE(why);
  EXPECT_THAT(*why, ::testing::HasSubstr(dir.string() + "' already holds a run"));
  EXPECT_FALSE(refuse_reuse(dir, true));
  fs::remove_all(dir);
}

TEST(RunFolder, ForceRemovesWhatARunWroteAndNothingElse) {
  const fs::path dir = fresh("force");
  for (const char* f : {"result.json", "run.mcap", "series/heights.csv", "logs/autonomy-mav1.log",
                        "devices/mav1/down.sock", "devices.json", "basestation.yaml",
                        "mav1-autonomy.yaml", "top_view.png", "height_mav1.png"})
    touch(dir / f);
  for (const char* f : {"notes.txt", "mine/result.json", "height.png", "autonomy.yaml"})
    touch(dir / f);
  clear_previous_run(dir);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename());
  EXPECT_THAT(left,
              ::testing::UnorderedElementsAre("notes.txt", "mine", "height.png", "autonomy.yaml"));
  EXPECT_TRUE(fs::exists(dir / "mine/result.json"));
  fs::remove_all(dir);
}

TEST(RunFolder, TheUdpPortsOfADeviceMap) {
  const auto map = nlohmann::json::parse(R"({
    "downlink": "udp:127.0.0.1:40231", "scenario": "c3_picking_bench",
    "vehicles": [{"id": "mav1", "payload_bus": "udp:127.0.0.1:52897"},
                 {"id": "mav2", "payload_bus": "socketcan:vcan0"},
                 {"id": "mav3", "payload_bus": "udp:127.0.0.1:99999"}]})");
  const auto ports = udp_ports_of_device_map(map);
  EXPECT_EQ(ports, (std::map<std::string, std::uint16_t>{{"mav1/downlink", 40231},
                                                         {"mav1/payload_bus", 52897}}));
  EXPECT_TRUE(udp_ports_of_device_map(nlohmann::json::parse(R"({"vehicles": 3})")).empty());
  EXPECT_TRUE(udp_ports_of_device_map(nlohmann::json::parse("[1, 2]")).empty());
}

TEST(RunFolder, AServeSessionKeepsTheEarlierPortsAndMovesItsFilesToPrevious) {
  const fs::path dir = fresh("serve");
  std::ofstream(dir / "devices.json")
      << R"({"downlink": "udp:127.0.0.1:40231", "vehicles": [{"id": "mav1"}]})";
  touch(dir / "run.mcap");
  touch(dir / "logs/serve.log");
  touch(dir / "previous/run.mcap");  // an older session's: replaced
  touch(dir / "previous/old-only.txt");
  const auto ports = keep_serve_session(dir);
  EXPECT_EQ(ports.at("mav1/downlink"), 40231);
  EXPECT_FALSE(fs::exists(dir / "devices.json")) << "a driver would read the old map";
  EXPECT_FALSE(fs::exists(dir / "run.mcap"));
  EXPECT_TRUE(fs::exists(dir / "previous/devices.json"));
  EXPECT_TRUE(fs::exists(dir / "previous/run.mcap"));
  EXPECT_TRUE(fs::exists(dir / "previous/logs/serve.log"));
  EXPECT_FALSE(fs::exists(dir / "previous/old-only.txt"));
  // A map the earlier session died writing costs only the ports.
  std::ofstream(dir / "devices.json") << R"({"downlink": "udp:127.0.0.1:4)";
  EXPECT_TRUE(keep_serve_session(dir).empty());
  // A new folder: nothing to keep.
  EXPECT_TRUE(keep_serve_session(dir / "new").empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rig::app
