// The scenario builder on the real model files: the world and a MAV with its
// devices, opened on real ptys and sockets, without any process. What it
// builds is checked against the scenario and the geometry.
#include "rig/app/scenario_builder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <set>

#include "rig/app/run_report.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kSource = HILRIG_TEST_SOURCE_DIR;

class ScenarioBuilderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = fs::temp_directory_path() / ("hilrig-builder-" + std::to_string(::getpid()));
    fs::remove_all(out_);
    fs::create_directories(out_);
  }
  void TearDown() override { fs::remove_all(out_); }
  fs::path out_;
};

TEST_F(ScenarioBuilderTest, BuildsTheLandingWorldAndAMavStandingOnItsFeetWithItsDevices) {
  const auto scenario = rig::scenario::Scenario::load(kSource / "models/scenarios/c1_landing.yaml");
  rig::app::ScenarioBuilder builder(
      scenario, {.models_dir = kSource / "models", .out_dir = out_, .camera_scale = 0.25});
  auto world = builder.build_world();
  EXPECT_EQ(world.steps_per_period * world.step_ns, 20'000'000);  // control_period_s 0.02
  ASSERT_TRUE(world.landing_vehicle);
  EXPECT_TRUE(world.atmosphere);  // realistic sensors, the default: the arena's GNSS error
  auto radio = builder.build_radio(world);
  rig::app::SceneCache scenes([&](double t) { return world.scene_at(t); });
  bool late = false;
  auto mav = builder.build_mav(world, scenario.vehicles[0], scenes, late);
  // Resting on its feet: the feet at ground level, the body above them.
  const auto p = mav->body->state().p_world_m;
  EXPECT_NEAR(p.x(), -35.0, 1e-9);
  EXPECT_NEAR(p.y(), -22.0, 1e-9);
  EXPECT_GT(mav->rest_z_m, 0.1);
  EXPECT_NEAR(mav->feet_height_m(), 0.0, 1e-9);
  // A landing MAV: FC and feet on ptys, two cameras, no payload.
  ASSERT_TRUE(mav->devices.fc && mav->devices.feet && mav->devices.cameras);
  EXPECT_FALSE(mav->devices.payload);
  EXPECT_TRUE(fs::exists(out_ / "devices/mav1/fc"));
  EXPECT_TRUE(fs::exists(out_ / "devices/mav1/feet"));
  EXPECT_TRUE(isatty(-1) == 0);
  EXPECT_EQ(mav->devices.cameras->cameras().streams().size(), 2u);
  EXPECT_EQ(mav->devices.all().size(), 3u);
  std::vector<std::unique_ptr<rig::app::Mav>> mavs;
  mavs.push_back(std::move(mav));
  EXPECT_NO_THROW(builder.build_faults(world, *radio, mavs));
}

TEST_F(ScenarioBuilderTest, APickingMavGetsItsPayloadOnTheBus) {
  const auto scenario =
      rig::scenario::Scenario::load(kSource / "models/scenarios/c3_picking_bench.yaml");
  EXPECT_EQ(scenario.judge, "survival");  // no vehicle to land on
  rig::app::ScenarioBuilder builder(
      scenario, {.models_dir = kSource / "models", .out_dir = out_, .camera_scale = 0.25});
  auto world = builder.build_world();
  EXPECT_TRUE(world.disks);
  rig::app::SceneCache scenes([&](double t) { return world.scene_at(t); });
  bool late = false;
  auto mav = builder.build_mav(world, scenario.vehicles[0], scenes, late);
  ASSERT_TRUE(mav->devices.payload);
  EXPECT_EQ(mav->devices.payload->payload().host_address().rfind("udp:127.0.0.1:", 0), 0u);
}

TEST_F(ScenarioBuilderTest, TheReportsAreWrittenWhole) {
  const fs::path file = out_ / "result.json";
  rig::app::write_json_atomically(file, {{"outcome", "landed"}});
  EXPECT_TRUE(fs::exists(file));
  EXPECT_FALSE(fs::exists(out_ / "result.json.tmp"));
  const auto scenario = rig::scenario::Scenario::load(kSource / "models/scenarios/c1_landing.yaml");
  const auto j = rig::app::result_json(
      scenario, {.outcome = "landed", .success = true, .t_landed_s = 21.5, .detail = "ok"}, {});
  EXPECT_EQ(j["outcome"], "landed");
  EXPECT_EQ(j["t_landed_s"], 21.5);
  EXPECT_TRUE(j["t_touchdown_s"].is_null());
  EXPECT_EQ(j["clock"], "lockstep");
}

}  // namespace

namespace {

// Seeds by name: each source its own, the same on every run of the scenario seed.
TEST_F(ScenarioBuilderTest, EveryRandomSourceHasItsOwnSeedFromItsName) {
  auto scenario = rig::scenario::Scenario::load(kSource / "models/scenarios/c1_landing.yaml");
  rig::app::ScenarioBuilder builder(scenario, {.models_dir = kSource / "models", .out_dir = out_});
  const auto a = builder.build_world();
  const auto b = builder.build_world();
  const std::vector<std::string> names = {
      "mav1/fc/line",       "mav1/feet/line", "mav1/feet/switches", "mav1/cameras/bottom",
      "mav1/cameras/front", "mav2/feet/line", "radio/relay",        "basestation/gnss/receiver"};
  std::set<std::uint64_t> seeds;
  for (const auto& n : names) {
    seeds.insert(a.world->derive_seed(n));
    EXPECT_EQ(a.world->derive_seed(n), b.world->derive_seed(n)) << n;
  }
  EXPECT_EQ(seeds.size(), names.size());
  scenario.seed += 1;
  rig::app::ScenarioBuilder other(scenario, {.models_dir = kSource / "models", .out_dir = out_});
  EXPECT_NE(other.build_world().world->derive_seed("mav1/feet/line"),
            a.world->derive_seed("mav1/feet/line"));
}

}  // namespace
