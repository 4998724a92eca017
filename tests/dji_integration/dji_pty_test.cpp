// End to end over a real pty: the emulated N1 (with a kinematic vehicle) runs
// on the master side of the transport's VirtualSerialDevice in its own thread
// on wall-clock time, throttled to 230400 Bd; the driver opens the stable
// symlink as a SerialPort. Handshake, control authority, take-off, 50 Hz
// movement control, loss of authority when the RC switch leaves F, landing,
// and reconnection after the rig closes the pty.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <future>
#include <thread>

#include "../rig_devices_fc/fc_harness.hpp"
#include "autonomy/drivers/dji_driver.hpp"
#include "autonomy/drivers/dji_serial_port.hpp"
#include "firmware_bridge/transport/event_loop.hpp"
#include "firmware_bridge/transport/virtual_serial_device.hpp"
#include "rig/devices/flight_controller_link.hpp"

namespace dji_integration {
namespace {

namespace dji = firmware_bridge::dji;
namespace fs = std::filesystem;
namespace transport = firmware_bridge::transport;
using autonomy::drivers::DjiDriver;
using autonomy::drivers::DjiDriverConfig;
using rig::devices::RcMode;
using rig::devices::testing::kAppId;
using rig::devices::testing::kAppKey;
using namespace std::chrono_literals;

fs::path source_dir() {
  const char* s = std::getenv("HILRIG_SOURCE_DIR");
  return s ? fs::path(s) : fs::path(HILRIG_TEST_SOURCE_DIR);
}

// The rig side: emulator + vehicle on the pty master through a
// FlightControllerLink, stepped every 1 ms of wall time.
class PtyAircraft {
 public:
  explicit PtyAircraft(fs::path link) : link_(std::move(link)) {
    vehicle_.task_climb_rate_m_s = 3.0;  // keep the test short
    vehicle_.task_sink_rate_m_s = 2.0;
    std::promise<void> ready;
    auto started = ready.get_future();
    thread_ = std::thread([this, r = std::move(ready)]() mutable { run(r); });
    started.get();
  }
  ~PtyAircraft() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

  std::atomic<RcMode> rc_mode{RcMode::f};  //!< the pilot's switch
  std::atomic<bool> disconnect{false};     //!< close the pty once, reopen 300 ms later
  //! Valid after stop().
  rig::devices::FlightControllerCounters counters;

 private:
  void run(std::promise<void>& ready) {
    const auto params = rig::devices::FlightControllerParams::load_file(
        source_dir() / "models/devices/flight_controller.yaml");
    rig::devices::FlightControllerScenario scenario;
    scenario.app_id = kAppId;
    scenario.app_key_hex = kAppKey;
    rig::devices::FlightControllerEmulator fc(params, scenario, vehicle_);
    transport::EventLoop loop;
    transport::VirtualSerialDevice device(
        {.link_path = link_, .baud_rate = 230400, .throttle = true, .seed = 11});
    rig::devices::FlightControllerLink link(fc, device);
    const auto t0 = std::chrono::steady_clock::now();
    auto sim_ns = [&] { return (std::chrono::steady_clock::now() - t0).count(); };
    std::int64_t last_ns = 0;
    std::optional<std::int64_t> reconnect_at;
    loop.add_periodic_timer(1ms, [&] {
      const std::int64_t t = sim_ns();
      vehicle_.s.rc.mode = rc_mode.load();
      vehicle_.step(std::max<std::int64_t>(t - last_ns, 1) * 1e-9);
      last_ns = t;
      link.service(t, transport::ShaperClock::now());
      if (disconnect.exchange(false)) {
        device.disconnect();
        reconnect_at = t + 300'000'000;
      }
      if (reconnect_at && t >= *reconnect_at) {
        device.reconnect();
        reconnect_at.reset();
      }
    });
    ready.set_value();
    while (!stop_) loop.run_once(5ms);
    counters = fc.counters();
  }

  fs::path link_;
  rig::devices::testing::KinematicVehicle vehicle_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

DjiDriverConfig config() {
  DjiDriverConfig c;
  c.app_id = kAppId;
  c.app_key_hex = kAppKey;
  c.bundle_id = "org.hilrig.autonomy";
  c.load_timing(firmware_bridge::params::ParameterNode::load_file(
                    source_dir() / "models/devices/flight_controller.yaml")
                    .child("driver"));
  // Wall-clock run on a shared 2-core CI machine: allow scheduling stalls. The
  // model's 100 ms is exercised on the virtual clock (dji_driver_test).
  c.ack_timeout_s = 1.0;
  c.activation_timeout_s = 2.0;
  return c;
}

fs::path scratch(const std::string& name) {
  const auto dir =
      fs::temp_directory_path() / ("hilrig-dji-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::uint8_t status(const DjiDriver& fc) {
  const auto& l = fc.latest();
  return l && l->data.has(dji::BroadcastItem::flight_status) ? l->data.flight_status : 0;
}

// Spins until `done` or `limit` of wall time.
bool spin_until(DjiDriver& fc, const std::function<bool()>& done, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    fc.spin_for(10ms);
  }
  return true;
}

TEST(DjiPty, HandshakeTakeOffMoveLoseAuthorityAndLand) {
  const auto dir = scratch("flight");
  PtyAircraft aircraft(dir / "devices/mav1/fc");
  autonomy::drivers::DjiSerialPort port(
      {.path = (dir / "devices/mav1/fc").string(), .baud_rate = 230400});
  ASSERT_TRUE(port.open());
  DjiDriver fc(port, config());
  int lost = 0;
  fc.on_lost_authority([&] { ++lost; });

  auto r = fc.handshake();
  ASSERT_TRUE(r) << r.message;
  EXPECT_EQ(fc.version()->hardware, "M100");
  r = fc.obtain_control();
  ASSERT_TRUE(r) << r.message;
  r = fc.take_off();
  ASSERT_TRUE(r) << r.message;
  ASSERT_TRUE(spin_until(
      fc, [&] { return status(fc) == 3; }, 10s))
      << "never in air";
  // The status and the position may come from different broadcasts (a loaded
  // machine delays the reader): the take-off goes on climbing past 1 m.
  EXPECT_TRUE(spin_until(
      fc, [&] { return fc.latest()->data.position.height_m > 1.0F; }, 3s))
      << "stopped at " << fc.latest()->data.position.height_m << " m";

  // Movement control at 50 Hz: 2 m/s north for 1.5 s.
  const auto sent0 = fc.counters().movement_sent;
  fc.set_movement(dji::MovementControl{*dji::MovementMode::from_byte(0x48), 2, 0, 0, 0});
  fc.spin_for(1500ms);
  const auto sent = fc.counters().movement_sent - sent0;
  // 75 at exactly 50 Hz; a loaded machine may stall the loop past a period
  // (the driver skips rather than bursts). The exact rate is checked on the
  // virtual clock in dji_driver_test.
  EXPECT_GE(sent, 38U) << "about 50 Hz over 1.5 s (half of it on a saturated machine)";
  EXPECT_LE(sent, 77U) << "never faster than 50 Hz";
  EXPECT_NEAR(fc.latest()->data.velocity.v_ground_m_s.x, 2.0, 0.2);

  // The pilot flips the switch to A: the aircraft pushes lost authority.
  aircraft.rc_mode = RcMode::a;
  ASSERT_TRUE(spin_until(
      fc, [&] { return lost == 1; }, 1s))
      << "no lost-authority push";
  EXPECT_FALSE(fc.has_authority());
  EXPECT_EQ(fc.obtain_control().code & 0xFF, 0x00) << "refused outside F";
  aircraft.rc_mode = RcMode::f;
  r = fc.obtain_control();
  ASSERT_TRUE(r) << r.message;

  r = fc.land();
  ASSERT_TRUE(r) << r.message;
  ASSERT_TRUE(spin_until(
      fc, [&] { return status(fc) == 4 || status(fc) == 5; }, 2s));
  ASSERT_TRUE(spin_until(
      fc, [&] { return status(fc) == 1; }, 10s))
      << "never back to standby";
  EXPECT_EQ(fc.counters().timeouts, 0U);
  EXPECT_EQ(fc.parser_counters().rejected_frames(), 0U);
  EXPECT_GT(fc.counters().broadcasts, 200U);

  aircraft.stop();
  // Every command crossed the pty; those that arrived after the switch left F
  // (a race of at most one period) were ignored, none were lost.
  EXPECT_EQ(aircraft.counters.movement_accepted + aircraft.counters.movement_ignored,
            fc.counters().movement_sent);
  EXPECT_LE(aircraft.counters.movement_ignored, 10U) << "the push arrives within a few periods";
  EXPECT_EQ(aircraft.counters.lost_authority_pushes, 1U);
  EXPECT_EQ(aircraft.counters.unknown_commands, 0U);
  fs::remove_all(dir);
}

TEST(DjiPty, ReconnectsAfterTheRigClosesThePty) {
  const auto dir = scratch("hangup");
  PtyAircraft aircraft(dir / "fc");
  autonomy::drivers::DjiSerialPort port({.path = (dir / "fc").string(), .baud_rate = 230400});
  ASSERT_TRUE(port.open());
  DjiDriver fc(port, config());
  ASSERT_TRUE(fc.handshake());
  ASSERT_TRUE(fc.obtain_control());
  aircraft.disconnect = true;
  ASSERT_TRUE(spin_until(
      fc, [&] { return !fc.connected(); }, 2s))
      << "hang-up not seen";
  EXPECT_EQ(fc.take_off().error, autonomy::drivers::DjiError::not_activated);
  const bool back = spin_until(
      fc, [&] { return static_cast<bool>(fc.ensure_connected()); }, 5s);
  ASSERT_TRUE(back) << "no reconnection";
  EXPECT_EQ(fc.counters().reconnects, 1U);
  ASSERT_TRUE(fc.obtain_control());
  EXPECT_TRUE(fc.take_off());
  fc.spin_for(200ms);
  EXPECT_FALSE(fc.broadcast_stale());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dji_integration
