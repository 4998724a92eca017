// Emulated payload node <-> CAN over UDP on loopback <-> autonomy's
// PayloadNodeDriver: status at 100 Hz with the rod switch and LIDAR, magnet
// commands obeyed, the command timeout switching the magnet off, bad frames counted.
#include <gtest/gtest.h>

#include "autonomy/drivers/payload_node_driver.hpp"
#include "firmware_bridge/payload/can_conversion.hpp"
#include "firmware_bridge/transport/can_bus.hpp"
#include "harness.hpp"
#include "rig/devices/payload_node_emulator.hpp"

namespace devices_test {
namespace {

namespace pl = firmware_bridge::payload;
namespace transport = firmware_bridge::transport;
using autonomy::drivers::PayloadNodeDriver;
using autonomy::drivers::PayloadNodeDriverConfig;

//! The rig side: the bus hub and the node emulator, served from the test's loop.
struct NodeOnBus {
  explicit NodeOnBus(std::uint16_t port)
      : config(rig::devices::PayloadNodeConfig::load(load_model("devices/payload_node.yaml"))),
        node(config),
        hub(transport::open_can_bus("udp-hub:127.0.0.1:" + std::to_string(port))),
        start(transport::Clock::now()) {}
  double now_s() const {
    return std::chrono::duration<double>(transport::Clock::now() - start).count();
  }
  //! Receives what is waiting, then sends what is due.
  void service() {
    while (auto f = hub->receive()) {
      if (auto pf = pl::from_can_frame(*f)) node.receive(now_s(), *pf);
    }
    for (const auto& f : node.update(now_s(), inputs)) hub->send(pl::to_can_frame(f));
  }
  rig::devices::PayloadNodeConfig config;
  rig::devices::PayloadNodeEmulator node;
  std::unique_ptr<transport::CanBus> hub;
  transport::Clock::time_point start;
  rig::devices::PayloadNodeInputs inputs;
};

struct Bench {
  Bench()
      : port(free_port(SOCK_DGRAM)),
        rig(port),
        driver(PayloadNodeDriverConfig::load(load_model("devices/payload_node.yaml"),
                                             "udp:127.0.0.1:" + std::to_string(port)),
               [this](const pl::Status& s) { statuses.push_back(s); }) {
    loop.add_periodic_timer(1ms, [this] { rig.service(); });
    driver.attach(loop);
  }
  ~Bench() { driver.detach(); }
  void run_for(std::chrono::milliseconds d) {
    run_until(
        loop, [] { return false; }, d);
  }
  std::uint16_t port;
  NodeOnBus rig;
  transport::EventLoop loop;
  std::vector<pl::Status> statuses;
  PayloadNodeDriver driver;
};

TEST(PayloadNodeEndToEnd, StatusAt100HzCarriesRodSwitchAndLidar) {
  Bench b;
  b.rig.inputs.rod_switch_closed = true;
  b.rig.inputs.lidar.distance_cm = 412;
  b.rig.inputs.lidar_fresh = true;
  b.run_for(1000ms);
  // Every status the node sent arrived, but for the first few that may leave before
  // the driver's announcement reaches the hub. The exact 100 Hz grid is checked on
  // simulated time in emulator_test.cpp; here, on a shared machine, at least 70 %.
  const auto sent = b.rig.node.counters().status_sent;
  EXPECT_LE(b.statuses.size(), sent);
  EXPECT_GE(b.statuses.size() + 3, sent);
  EXPECT_GE(static_cast<double>(sent), 0.7 * 100.0 * b.rig.now_s())
      << "late timers " << b.loop.late_timer_count();
  ASSERT_TRUE(b.driver.last_status());
  EXPECT_TRUE(b.driver.last_status()->rod_switch_closed);
  EXPECT_EQ(b.driver.last_status()->lidar_distance_cm, 412);
  EXPECT_EQ(b.driver.last_status()->lidar_status, pl::LidarStatus::kOk);
  EXPECT_EQ(b.driver.counters().lost_status, 0u);
  ASSERT_TRUE(b.driver.last_heartbeat());
  EXPECT_EQ(b.driver.last_heartbeat()->state, pl::NodeState::kRunning);
  EXPECT_TRUE(b.driver.receiving(transport::Clock::now()));

  b.rig.inputs.lidar.status = rig::sensors::LidarReturn::kNoReturn;
  b.rig.inputs.lidar.distance_cm = 1;
  b.run_for(50ms);
  EXPECT_EQ(b.driver.last_status()->lidar_status, pl::LidarStatus::kNoReturn);
}

TEST(PayloadNodeEndToEnd, MagnetFollowsCommandsAndTimesOutWhenTheyStop) {
  Bench b;
  b.run_for(100ms);
  EXPECT_FALSE(b.rig.node.magnet_on());
  b.driver.set_magnet(true);
  b.run_for(100ms);
  EXPECT_TRUE(b.rig.node.magnet_on());
  ASSERT_TRUE(b.driver.last_status());
  EXPECT_TRUE(b.driver.last_status()->magnet_on);
  b.run_for(700ms);  // the 10 Hz command keeps it on past the 0.5 s timeout
  EXPECT_TRUE(b.rig.node.magnet_on());
  EXPECT_GE(b.rig.node.counters().commands, 7u);

  b.driver.set_commanding(false);  // the autonomy goes silent
  b.run_for(700ms);
  EXPECT_FALSE(b.rig.node.magnet_on());
  EXPECT_TRUE(b.driver.last_status()->command_timeout);
  EXPECT_FALSE(b.driver.last_status()->magnet_on);
  EXPECT_EQ(b.rig.node.counters().command_timeouts, 1u);

  b.driver.set_commanding(true);
  b.driver.set_magnet(false);
  b.run_for(50ms);
  EXPECT_FALSE(b.driver.last_status()->command_timeout);
}

TEST(PayloadNodeEndToEnd, BadFramesOnTheBusAreCountedByBothEnds) {
  Bench b;
  b.run_for(50ms);
  auto stranger = transport::open_can_bus("udp:127.0.0.1:" + std::to_string(b.port));
  // A status with a wrong length, and a magnet command with an unknown value.
  transport::CanFrame bad_status{.id = b.rig.config.ids.status(), .dlc = 5};
  transport::CanFrame bad_command{.id = b.rig.config.ids.magnet_command(), .dlc = 2};
  bad_command.data[1] = 7;
  stranger->send(bad_status);
  stranger->send(bad_command);
  b.run_for(100ms);
  EXPECT_EQ(b.driver.counters().bad_dlc, 1u);
  EXPECT_EQ(b.rig.node.counters().rejected, 1u);
  EXPECT_FALSE(b.rig.node.magnet_on());
  EXPECT_TRUE(b.driver.receiving(transport::Clock::now()));
}

}  // namespace
}  // namespace devices_test
