// The autonomy's DJI driver against the emulated N1 on a virtual clock (and
// against a scripted silent/garbage port): handshake, activation errors,
// control authority, take-off, 50 Hz movement, landing, lost authority,
// broadcast timestamps, timeouts and reconnection after a hang-up.
#include "autonomy/drivers/dji_driver.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "emulated_port.hpp"

namespace dji_integration {
namespace {

namespace dji = firmware_bridge::dji;
using autonomy::drivers::DjiDriver;
using autonomy::drivers::DjiDriverConfig;
using autonomy::drivers::DjiError;
using rig::devices::RcMode;
using rig::devices::testing::FcHarness;
using rig::devices::testing::kAppId;
using rig::devices::testing::kAppKey;
using namespace std::chrono_literals;

DjiDriverConfig driver_config() {
  DjiDriverConfig c;
  c.app_id = kAppId;
  c.app_key_hex = kAppKey;
  c.bundle_id = "org.hilrig.autonomy";
  const auto root = firmware_bridge::params::ParameterNode::load_file(
      std::filesystem::path(std::getenv("HILRIG_SOURCE_DIR") ? std::getenv("HILRIG_SOURCE_DIR")
                                                             : HILRIG_TEST_SOURCE_DIR) /
      "models/devices/flight_controller.yaml");
  c.load_timing(root.child("driver"));
  return c;
}

struct Bench {
  FcHarness h;
  EmulatedPort port{h};
  DjiDriver fc;
  explicit Bench(DjiDriverConfig c = driver_config()) : fc(port, std::move(c)) {}
  std::uint8_t status() const {
    return fc.latest() && fc.latest()->data.has(dji::BroadcastItem::flight_status)
               ? fc.latest()->data.flight_status
               : 0;
  }
};

TEST(DjiDriver, HandshakeReadsTheM100AndSetsFrequencies) {
  Bench b;
  const auto r = b.fc.handshake();
  ASSERT_TRUE(r) << r.message;
  ASSERT_TRUE(b.fc.version());
  EXPECT_EQ(b.fc.version()->hardware, "M100");
  EXPECT_EQ(b.fc.version()->firmware, 0x03010A00U);
  EXPECT_FALSE(b.fc.version()->activated) << "the first query precedes activation";
  EXPECT_TRUE(b.fc.activated());
  EXPECT_TRUE(b.h.fc.activated());
  // The aircraft now runs the rates the driver asked for.
  const auto& codes = driver_config().frequency_codes;
  for (std::size_t i = 0; i < dji::kBroadcastItems; ++i) {
    const auto hz = dji::frequency_hz(static_cast<dji::FrequencyCode>(codes[i]));
    if (hz) {
      EXPECT_EQ(b.h.fc.broadcast_rates_hz()[i], *hz) << "item " << i;
    }
  }
}

TEST(DjiDriver, ActivationRefusalIsExplained) {
  auto c = driver_config();
  c.app_id = kAppId + 7;
  Bench b(c);
  const auto r = b.fc.handshake();
  EXPECT_EQ(r.error, DjiError::refused);
  EXPECT_EQ(r.code, 6);
  EXPECT_NE(r.message.find("server refused"), std::string::npos) << r.message;
  EXPECT_FALSE(b.fc.activated());
  const auto o = b.fc.obtain_control();
  EXPECT_EQ(o.error, DjiError::not_activated);
}

TEST(DjiDriver, ObtainControlOutsideFIsRefused) {
  Bench b;
  ASSERT_TRUE(b.fc.handshake());
  b.h.vehicle.s.rc.mode = RcMode::p;
  const auto r = b.fc.obtain_control();
  EXPECT_EQ(r.error, DjiError::refused);
  EXPECT_NE(r.message.find("not in F"), std::string::npos) << r.message;
  EXPECT_FALSE(b.fc.has_authority());
}

TEST(DjiDriver, FlightTakeOffMoveLand) {
  Bench b;
  ASSERT_TRUE(b.fc.handshake());
  ASSERT_TRUE(b.fc.obtain_control());
  const auto tk = b.fc.take_off();
  ASSERT_TRUE(tk) << tk.message;
  b.fc.spin_for(4s);
  EXPECT_EQ(b.status(), 3) << "in air";
  EXPECT_GT(b.fc.latest()->data.position.height_m, 1.0F);

  // Movement control: 2 m/s north, hold height, at 50 Hz for 3 s.
  const auto accepted0 = b.h.fc.counters().movement_accepted;
  const auto sent0 = b.fc.counters().movement_sent;
  b.fc.set_movement(dji::MovementControl{*dji::MovementMode::from_byte(0x48), 2, 0, 0, 0});
  b.fc.spin_for(3s);
  const auto sent = b.fc.counters().movement_sent - sent0;
  EXPECT_NEAR(static_cast<double>(sent), 150.0, 2.0) << "50 Hz";
  EXPECT_EQ(b.h.fc.counters().movement_accepted - accepted0, sent);
  EXPECT_NEAR(b.fc.latest()->data.velocity.v_ground_m_s.x, 2.0, 0.05);
  EXPECT_EQ(b.h.vehicle.brakes, 0);

  b.fc.stop_movement();
  const auto l = b.fc.land();
  ASSERT_TRUE(l) << l.message;
  b.fc.spin_for(1s);
  EXPECT_EQ(b.status(), 4) << "landing";
  b.fc.spin_for(5s);
  EXPECT_EQ(b.status(), 1) << "standby after finishing landing";
  EXPECT_EQ(b.fc.counters().timeouts, 0U);
  EXPECT_EQ(b.fc.parser_counters().rejected_frames(), 0U);
}

TEST(DjiDriver, LostAuthorityStopsStreaming) {
  Bench b;
  ASSERT_TRUE(b.fc.handshake());
  ASSERT_TRUE(b.fc.obtain_control());
  int calls = 0;
  b.fc.on_lost_authority([&] { ++calls; });
  b.fc.set_movement(dji::MovementControl{*dji::MovementMode::from_byte(0x48), 0, 0, 0, 0});
  b.fc.spin_for(200ms);
  b.h.vehicle.s.rc.mode = RcMode::a;
  b.fc.spin_for(100ms);
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(b.fc.has_authority());
  EXPECT_TRUE(b.fc.authority_lost());
  const auto sent = b.fc.counters().movement_sent;
  b.fc.spin_for(200ms);
  EXPECT_EQ(b.fc.counters().movement_sent, sent) << "no movement without authority";
  b.h.vehicle.s.rc.mode = RcMode::f;
  ASSERT_TRUE(b.fc.obtain_control());
  EXPECT_FALSE(b.fc.authority_lost());
}

TEST(DjiDriver, BroadcastTimesFollowTheAircraftClock) {
  Bench b;
  ASSERT_TRUE(b.fc.handshake());
  std::vector<std::pair<double, std::int64_t>> times;
  b.fc.on_broadcast([&](const auto& bc) {
    if (bc.data.has(dji::BroadcastItem::time))
      times.emplace_back(bc.fc_time_s, bc.received.count());
  });
  b.fc.spin_for(1s);
  ASSERT_GE(times.size(), 95U);
  for (std::size_t i = 1; i < times.size(); ++i) {
    EXPECT_NEAR(times[i].first - times[i - 1].first, 0.01, 1e-9) << "100 Hz, 4 ticks apart";
    // Received at or just after its stamp (read in 7-byte chunks within 1 ms).
    EXPECT_NEAR(times[i].second * 1e-9 - times[i].first, 0.0, 0.0015);
  }
  EXPECT_FALSE(b.fc.broadcast_stale());
}

// A port that accepts writes and never answers, on a virtual clock.
class SilentPort : public autonomy::drivers::DjiPort {
 public:
  std::int64_t t_ns = 0;
  std::vector<std::uint8_t> rx;  // bytes to hand out once
  std::size_t writes = 0;
  PortIo read(std::span<std::uint8_t> buffer) override {
    if (rx.empty()) return {PortStatus::would_block, 0};
    const std::size_t n = std::min(buffer.size(), rx.size());
    std::copy_n(rx.begin(), n, buffer.begin());
    rx.erase(rx.begin(), rx.begin() + static_cast<std::ptrdiff_t>(n));
    return {PortStatus::ok, n};
  }
  PortIo write(std::span<const std::uint8_t> bytes) override {
    ++writes;
    return {PortStatus::ok, bytes.size()};
  }
  void wait(std::chrono::nanoseconds timeout) override { t_ns += timeout.count(); }
  std::chrono::nanoseconds now() const override { return std::chrono::nanoseconds(t_ns); }
  bool reopen() override { return true; }
};

TEST(DjiDriver, TimeoutIsReportedAfterTheConfiguredTime) {
  SilentPort port;
  auto c = driver_config();
  DjiDriver fc(port, c);
  // Garbage and a frame with a bad CRC arrive, but no ACK.
  port.rx = {0x00, 0xAA, 0x13, 0x00, 0x22, 0x01};
  const auto r = fc.query_version();
  EXPECT_EQ(r.error, DjiError::timeout);
  EXPECT_NE(r.message.find("version query"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find(std::to_string(static_cast<int>(c.ack_timeout_s * 1000)) + " ms"),
            std::string::npos)
      << r.message;
  EXPECT_NEAR(port.t_ns * 1e-9, c.ack_timeout_s, 1e-3);
  EXPECT_EQ(fc.counters().timeouts, 1U);
  // A late ACK for the timed-out request is counted as stray, not taken for the next one.
  const auto late = dji::make_ack_code(dji::FrameHeader{2, false, dji::Encryption::none, 0}, 0);
  port.rx.assign(late.view().begin(), late.view().end());
  fc.poll();
  EXPECT_EQ(fc.counters().stray_acks, 1U);
}

TEST(DjiDriver, ReconnectsAfterAHangUp) {
  Bench b;
  ASSERT_TRUE(b.fc.handshake());
  ASSERT_TRUE(b.fc.obtain_control());
  b.port.hung = true;
  b.fc.spin_for(50ms);
  EXPECT_FALSE(b.fc.connected());
  EXPECT_FALSE(b.fc.has_authority());
  const auto r = b.fc.take_off();
  EXPECT_EQ(r.error, DjiError::not_activated) << r.message;
  b.port.reopen_ok = false;
  EXPECT_EQ(b.fc.ensure_connected().error, DjiError::disconnected);
  EXPECT_EQ(b.fc.ensure_connected().error, DjiError::disconnected) << "rate-limited";
  EXPECT_EQ(b.port.reopens, 1);
  b.port.reopen_ok = true;
  b.fc.spin_for(std::chrono::milliseconds(250));  // past reconnect_interval_s
  const auto rc = b.fc.ensure_connected();
  ASSERT_TRUE(rc) << rc.message;
  EXPECT_TRUE(b.fc.connected());
  EXPECT_TRUE(b.fc.activated());
  EXPECT_EQ(b.fc.counters().reconnects, 1U);
  EXPECT_EQ(b.fc.counters().hangups, 1U);
  EXPECT_TRUE(b.fc.obtain_control());
  EXPECT_TRUE(b.fc.take_off());
}

TEST(DjiDriver, EncryptedLinkAfterActivation) {
  auto c = driver_config();
  c.encrypt = true;
  Bench b(c);
  ASSERT_TRUE(b.fc.handshake());
  ASSERT_TRUE(b.fc.obtain_control());
  EXPECT_TRUE(b.h.fc.has_authority());
  EXPECT_GT(b.h.fc.parser_counters().frames, 0U);
  EXPECT_EQ(b.h.fc.counters().undecodable_encrypted, 0U);
  // With the wrong key the aircraft answers "encode error" and nothing runs.
  auto wrong = driver_config();
  wrong.encrypt = true;
  wrong.app_key_hex = std::string(64, '1');
  Bench w(wrong);
  // Activation is plaintext and succeeds; the first encrypted request after it fails.
  const auto r = w.fc.handshake();
  EXPECT_EQ(r.error, DjiError::refused);
  EXPECT_EQ(r.code, 2) << "encode error";
  EXPECT_NE(r.message.find("broadcast frequency"), std::string::npos) << r.message;
  EXPECT_FALSE(w.h.fc.has_authority());
  EXPECT_EQ(w.h.fc.counters().undecodable_encrypted, 1U);
}

}  // namespace
}  // namespace dji_integration
