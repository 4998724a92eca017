// Each fault kind changes what the wire carries the way docs/faults.md says,
// checked on the bytes and frames the emulators put on the wire, decoded with
// the same codecs the autonomy's drivers use: NMEA/UBX for the GNSS receiver,
// the DJI broadcast and ACKs for the N1, foot-switch frames, payload-node CAN
// frames. Faults that act on physics (motor failure, weak magnet, wind gust)
// are checked on the vehicle and world and, for the motor, on the broadcast.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../rig_devices_fc/fc_harness.hpp"
#include "../rig_vehicle/flight_fixture.hpp"
#include "fault_test_support.hpp"
#include "firmware_bridge/dji/parser.hpp"
#include "firmware_bridge/footswitch/footswitch_codec.hpp"
#include "firmware_bridge/gnss/stream_decoder.hpp"
#include "firmware_bridge/payload/payload_codec.hpp"
#include "rig/aircraft/fc_vehicle_adapter.hpp"
#include "rig/devices/foot_switch_emulator.hpp"
#include "rig/devices/gnss_receiver_emulator.hpp"
#include "rig/payload/gripper.hpp"

namespace rig::faults {
namespace {

namespace dji = firmware_bridge::dji;
namespace gnss = firmware_bridge::gnss;
namespace pl = firmware_bridge::payload;
using test::load_model;
using test::no_heights;
using test::schedule_of;

// ---- GNSS receiver: NMEA/UBX on the wire -------------------------------------------

// Two receivers with the same seeds over the same atmosphere; the fault acts on
// the second. Returns the decoded NED difference (faulty - nominal) per epoch.
struct GnssTwin {
  sensors::GnssAtmosphereParams atmosphere_params =
      sensors::GnssAtmosphereParams::load(load_model("sensors/gnss.yaml").child("atmosphere"));
  sensors::GnssReceiverParams receiver_params =
      sensors::GnssReceiverParams::load(load_model("sensors/gnss.yaml").child("receiver"));
  sensors::GnssAtmosphericError atmosphere_a{atmosphere_params, 11};
  sensors::GnssAtmosphericError atmosphere_b{atmosphere_params, 11};
  sensors::GnssReceiverModel a{receiver_params, 5};
  sensors::GnssReceiverModel b{receiver_params, 5};
  devices::GnssReceiverEmulator emulator{
      devices::GnssReceiverConfig::load(load_model("devices/gnss_receiver.yaml"))};
  gnss::LocalTangentFrame frame{gnss::Geodetic{24.4, 54.6, 10.0}};
  FaultInjector injector;

  explicit GnssTwin(const std::string& faults) : injector(schedule_of(faults)) {
    injector.add_gnss_receiver("mav1/gnss", b);
    injector.add_gnss_atmosphere(atmosphere_b);
  }

  struct Epoch {
    double t_s;
    std::optional<gnss::GnssFix> nominal, faulty;
    Eigen::Vector3d atmosphere;  //!< the nominal common error at this epoch
  };

  std::vector<Epoch> run(double seconds) {
    std::vector<Epoch> out;
    const Eigen::Vector3d p(3.0, -2.0, -5.0), v(1.0, 0.5, 0.0);
    for (int k = 1; k <= static_cast<int>(seconds * 5.0); ++k) {
      const double t = k * 0.2;
      injector.step(t, no_heights());
      atmosphere_a.advance_to(t);
      atmosphere_b.advance_to(t);
      const auto ma = a.step(0.2, p, v, atmosphere_a.error_ned_m());
      const auto mb = b.step(0.2, p, v, atmosphere_b.error_ned_m());
      const std::int64_t utc = 1'489'838'400'000'000'000LL + k * 200'000'000LL;
      Epoch e{t, decode(ma, utc), decode(mb, utc), atmosphere_a.error_ned_m()};
      out.push_back(e);
    }
    return out;
  }

  std::optional<gnss::GnssFix> decode(const sensors::GnssMeasurement& m, std::int64_t utc) {
    const auto bytes = emulator.make_epoch(devices::gnss_fix_from_measurement(m, frame, 0.0, utc));
    gnss::GnssStreamDecoder decoder;
    std::vector<gnss::GnssFix> fixes;
    decoder.feed(bytes, fixes);
    decoder.flush(fixes);
    for (const auto& f : fixes) {
      if (f.source == gnss::FixSource::kNmea) return f;  // the NMEA epoch
    }
    return std::nullopt;
  }

  Eigen::Vector3d ned(const gnss::GnssFix& f) const {
    const auto n = frame.to_ned({f.latitude_deg, f.longitude_deg, f.altitude_msl_m});
    return {n.north_m, n.east_m, n.down_m};
  }
};

TEST(FaultOnTheWire, GnssJumpMovesTheNmeaPositionByTheOffset) {
  GnssTwin twin(
      "  - {device: mav1/gnss, kind: gnss_jump, at_s: 1.0, duration_s: 2.0, "
      "offset_ned_m: [5, -4, 1.5]}\n");
  int during = 0;
  for (const auto& e : twin.run(5.0)) {
    ASSERT_TRUE(e.nominal && e.faulty) << e.t_s;
    const Eigen::Vector3d d = twin.ned(*e.faulty) - twin.ned(*e.nominal);
    // NMEA carries 1e-7 minutes (0.2 mm) horizontally and 0.1 m of altitude.
    const bool jumped = e.t_s >= 1.0 - 1e-9 && e.t_s < 3.0 - 1e-9;
    const Eigen::Vector3d expect = jumped ? Eigen::Vector3d(5, -4, 1.5) : Eigen::Vector3d::Zero();
    EXPECT_NEAR(d.x(), expect.x(), 1e-3) << e.t_s;
    EXPECT_NEAR(d.y(), expect.y(), 1e-3) << e.t_s;
    EXPECT_NEAR(d.z(), expect.z(), 0.11) << e.t_s;
    during += jumped;
  }
  EXPECT_EQ(during, 10);
}

TEST(FaultOnTheWire, GnssOutageSendsEpochsWithoutAFix) {
  GnssTwin twin("  - {device: mav1/gnss, kind: gnss_outage, at_s: 1.0, duration_s: 1.0}\n");
  for (const auto& e : twin.run(3.0)) {
    ASSERT_TRUE(e.faulty) << "the receiver keeps sending epochs in an outage";
    const bool out = e.t_s >= 1.0 - 1e-9 && e.t_s < 2.0 - 1e-9;
    EXPECT_EQ(e.faulty->fix_type == gnss::FixType::kNoFix, out) << e.t_s;
    EXPECT_NE(e.nominal->fix_type, gnss::FixType::kNoFix);
  }
}

TEST(FaultOnTheWire, GnssDriftScaleMultipliesTheCommonError) {
  GnssTwin twin("  - {device: world/gnss_atmosphere, kind: gnss_drift_scale, at_s: 0, scale: 3}\n");
  for (const auto& e : twin.run(2.0)) {
    const Eigen::Vector3d d = twin.ned(*e.faulty) - twin.ned(*e.nominal);
    const Eigen::Vector3d expect = 2.0 * e.atmosphere;
    EXPECT_NEAR(d.x(), expect.x(), 1e-3);
    EXPECT_NEAR(d.y(), expect.y(), 1e-3);
  }
  EXPECT_GT(twin.atmosphere_a.error_ned_m().head<2>().norm(), 0.1);  // a visible error to scale
}

// ---- the N1's broadcast with realistic sensors -------------------------------------

// One MAV standing on the ground, two N1s over two adapters with the same
// sensor seeds; the faults act on the second. Collects both broadcasts.
struct BroadcastTwin {
  vehicle::test::Flight flight;
  firmware_bridge::field_frame::FieldFrame field{{24.4, 54.6, 10.0}, 0.3};
  sensors::NavigationSensorParams params =
      sensors::NavigationSensorParams::load(test::source_dir() / "models/sensors");
  sensors::GnssAtmosphericError atmosphere_a{params.atmosphere, 3};
  sensors::GnssAtmosphericError atmosphere_b{params.atmosphere, 3};
  aircraft::FcVehicleAdapter adapter_a{*flight.mav, field, 0.0};
  aircraft::FcVehicleAdapter adapter_b{*flight.mav, field, 0.0};
  devices::FlightControllerEmulator fc_a{devices::testing::model_params(), {}, adapter_a};
  devices::FlightControllerEmulator fc_b{devices::testing::model_params(), {}, adapter_b};
  FaultInjector injector;
  dji::FrameParser parser_a, parser_b;
  std::vector<std::pair<double, dji::FlightData>> a, b;

  explicit BroadcastTwin(const std::string& faults) : injector(schedule_of(faults)) {
    adapter_a.use_realistic_sensors(params, atmosphere_a, 9);
    adapter_b.use_realistic_sensors(params, atmosphere_b, 9);
    injector.add_mav({.id = "mav1",
                      .gnss = &adapter_b.navigation()->receiver(),
                      .baro = &adapter_b.navigation()->barometer()});
  }

  static void collect(dji::FrameParser& parser, devices::FlightControllerEmulator& fc,
                      std::int64_t t_ns, std::vector<std::pair<double, dji::FlightData>>& out) {
    std::vector<devices::TimedBytes> bytes;
    fc.pop_due(t_ns, bytes);
    for (const auto& o : bytes) {
      parser.feed(o.bytes, [&](const dji::FrameView& v) {
        const auto m = dji::decode_message(v);
        if (m && std::holds_alternative<dji::FlightData>(*m))
          out.emplace_back(o.t_ns * 1e-9, std::get<dji::FlightData>(*m));
      });
    }
  }

  void run(double seconds) {
    const double end = flight.world->time_s() + seconds;
    while (flight.world->time_s() < end - 1e-9) {
      flight.world->step();
      const double t = flight.world->time_s();
      const auto t_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
      injector.step(t, no_heights());
      adapter_a.update(t);
      adapter_b.update(t);
      fc_a.step(t_ns);
      fc_b.step(t_ns);
      collect(parser_a, fc_a, t_ns, a);
      collect(parser_b, fc_b, t_ns, b);
    }
  }

  Eigen::Vector3d ned(const dji::FlightData& d) const {
    constexpr double kDeg = 180.0 / std::numbers::pi;
    const Eigen::Vector3d f = field.field_from_geodetic(
        {d.position.latitude_rad * kDeg, d.position.longitude_rad * kDeg, field.origin().height_m});
    return field.ned_from_field(f);
  }
  //! The last broadcast pair at or before t.
  std::pair<dji::FlightData, dji::FlightData> at(double t_s) const {
    std::size_t i = 0;
    while (i + 1 < a.size() && a[i + 1].first <= t_s + 1e-9) ++i;
    return {a.at(i).second, b.at(i).second};
  }
};

TEST(FaultOnTheWire, GnssJumpMovesTheBroadcastPositionByTheOffsetAfterTheFusionLag) {
  BroadcastTwin twin(
      "  - {device: mav1/gnss, kind: gnss_jump, at_s: 1.0, offset_ned_m: [6, -3, "
      "0]}\n");
  twin.run(8.0);
  ASSERT_GT(twin.a.size(), 700u);  // 100 Hz
  auto [a0, b0] = twin.at(0.99);
  EXPECT_LT((twin.ned(b0) - twin.ned(a0)).norm(), 1e-3);
  // Followed with the 1 s time constant: 63 % after 1 s, all of it after 7 s.
  auto [a1, b1] = twin.at(2.0);
  const Eigen::Vector3d d1 = twin.ned(b1) - twin.ned(a1);
  EXPECT_NEAR(d1.x(), 6.0 * (1.0 - std::exp(-1.0)), 0.5);
  auto [a7, b7] = twin.at(8.0);
  const Eigen::Vector3d d7 = twin.ned(b7) - twin.ned(a7);
  EXPECT_NEAR(d7.x(), 6.0, 0.02);
  EXPECT_NEAR(d7.y(), -3.0, 0.02);
  // The real position moves, not the estimate of it: the field origin does not
  // matter, only the difference; truth is the same MAV.
  EXPECT_GT(twin.ned(a7).norm(), 0.1);  // the nominal estimate carries GNSS error too
}

TEST(FaultOnTheWire, GnssOutageDropsTheBroadcastGpsHealthToZeroAndBack) {
  BroadcastTwin twin("  - {device: mav1/gnss, kind: gnss_outage, at_s: 1.0, duration_s: 3.0}\n");
  twin.run(6.0);
  EXPECT_GE(twin.at(0.9).second.position.gps_health, 3);
  // The last epoch with a fix was at 0.8 s; the N1 holds it valid for 1 s.
  EXPECT_GE(twin.at(1.75).second.position.gps_health, 3);
  EXPECT_EQ(twin.at(1.85).second.position.gps_health, 0);
  EXPECT_EQ(twin.at(2.5).second.position.gps_health, 0);
  EXPECT_EQ(twin.at(3.9).second.position.gps_health, 0);
  EXPECT_FALSE(twin.at(3.9).second.velocity.healthy);
  EXPECT_GE(twin.at(4.5).second.position.gps_health, 3);
  EXPECT_GE(twin.at(3.9).first.position.gps_health, 3);  // the nominal twin never lost it
}

TEST(FaultOnTheWire, BaroDriftRampMovesTheBroadcastHeightByRateTimesDuration) {
  BroadcastTwin twin(
      "  - {device: mav1/baro, kind: baro_drift_ramp, at_s: 1.0, duration_s: 4.0, "
      "rate_m_s: 0.25}\n");
  twin.run(7.0);
  auto height = [](const dji::FlightData& d) { return d.position.height_m; };
  auto [a0, b0] = twin.at(0.99);
  EXPECT_NEAR(height(b0) - height(a0), 0.0, 1e-3);
  auto [a3, b3] = twin.at(3.0);
  EXPECT_NEAR(height(b3) - height(a3), 0.25 * (2.0 - 0.3), 0.03);  // behind by the 0.3 s lag
  // The drift it added stays after the ramp ends, as a drift does.
  auto [a7, b7] = twin.at(7.0);
  EXPECT_NEAR(height(b7) - height(a7), 1.0, 0.02);
}

// ---- the N1: compass failsafe ------------------------------------------------------

// The physical chain: an ODE Matrice 100 hovering at 5 m under its emulated N1,
// whose magnetometer (FcVehicleAdapter) the compass_failsafe fault disturbs. The
// test plays the onboard computer on the wire: activation, control authority,
// 50 Hz movement control, and reads the ACKs, pushes and broadcasts.
struct N1OnOde {
  vehicle::test::Flight flight;
  firmware_bridge::field_frame::FieldFrame field{{24.4, 54.6, 10.0}, 0.3};
  sensors::MagnetometerParams mag =
      sensors::MagnetometerParams::load(load_model("sensors/magnetometer.yaml"));
  devices::FlightControllerParams params = devices::testing::model_params();
  std::unique_ptr<aircraft::FcVehicleAdapter> adapter;
  std::unique_ptr<devices::FlightControllerEmulator> fc;
  std::unique_ptr<FaultInjector> injector;
  dji::FrameParser parser;
  struct Frame {
    dji::FrameHeader header;
    std::optional<dji::Message> message;
    std::vector<std::uint8_t> data;
    double t_s;
    Eigen::Vector3d expected_field_gauss;  //!< truth: Earth + hard iron + disturbance, body
  };
  std::vector<Frame> rx;
  std::uint16_t seq = 0;
  double disturbance_gauss = 0;  // what the test scheduled, for the truth
  dji::MovementControl command{*dji::MovementMode::from_byte(0x58), 0, 0, 5.0f, 0};  // hold 5 m

  // Hovers at 5 m first (the vehicle's own N1 loop), then the emulator takes over.
  N1OnOde() {
    flight.hover_at(5.0);
    const double standing_m = vehicle::test::standing_height_m(flight.params);
    EXPECT_NEAR(flight.mav->state().p_world_m.z() - standing_m, 5.0, 0.3) << "hovering";
    adapter = std::make_unique<aircraft::FcVehicleAdapter>(*flight.mav, field, t_s());
    adapter->use_magnetometer(mag, 21);
    fc = std::make_unique<devices::FlightControllerEmulator>(
        params, devices::testing::FcHarness::default_scenario(), *adapter, t_ns());
  }
  double t_s() const { return flight.world->time_s(); }
  std::int64_t t_ns() const { return std::llround(t_s() * 1e9); }
  //! Schedules `faults` (text with absolute times) on the magnetometer.
  void schedule(const std::string& faults, double field_gauss) {
    injector = std::make_unique<FaultInjector>(schedule_of(faults));
    injector->add_mav({.id = "mav1", .magnetometer = adapter->magnetometer()});
    disturbance_gauss = field_gauss;
  }
  template <typename M>
  std::uint16_t send(const M& m) {
    const auto f = dji::make_message(dji::FrameHeader{2, false, dji::Encryption::none, seq}, m);
    fc->receive(f.view(), t_ns());
    return seq++;
  }
  Eigen::Vector3d expected_field_gauss(bool disturbed) const {
    const Eigen::Quaterniond q = field.q_ned_frd(flight.mav->state().q_world_body);
    return q.conjugate() * mag.field_ned_gauss + adapter->magnetometer()->hard_iron_gauss() +
           Eigen::Vector3d(0, 0, disturbed ? disturbance_gauss : 0.0);
  }
  //! Runs `seconds`, sending `command` every 20 ms.
  void run(double seconds) {
    const double end = t_s() + seconds;
    while (t_s() < end - 1e-9) {
      if (flight.world->steps() % 20 == 0) send(command);
      flight.world->step();
      if (injector) injector->step(t_s(), no_heights());
      adapter->update(t_s());
      fc->step(t_ns());
      std::vector<devices::TimedBytes> out;
      fc->pop_due(t_ns(), out);
      const bool disturbed =
          injector && !injector->schedule().faults().empty() && injector->schedule().active(0);
      for (const auto& o : out) {
        parser.feed(o.bytes, [&](const dji::FrameView& v) {
          rx.push_back({v.header,
                        dji::decode_message(v),
                        {v.data.begin(), v.data.end()},
                        o.t_ns * 1e-9,
                        expected_field_gauss(disturbed)});
        });
      }
    }
  }
  int code(std::uint16_t request_seq) {
    run(0.005);
    for (const auto& r : rx) {
      if (r.header.is_ack && r.header.seq == request_seq) {
        const auto c = dji::AckCode::decode(r.data);
        return c ? c->code : -2;
      }
    }
    return -1;
  }
  template <typename M>
  std::vector<std::pair<M, Frame>> pushes() const {
    std::vector<std::pair<M, Frame>> out;
    for (const auto& r : rx) {
      if (!r.header.is_ack && r.message && std::holds_alternative<M>(*r.message))
        out.emplace_back(std::get<M>(*r.message), r);
    }
    return out;
  }
  void activate_obtain_and_broadcast_magnetometer() {
    send(dji::VersionQuery{});
    ASSERT_EQ(code(send(dji::ActivateRequest{devices::testing::kAppId, 2, 0x03010A00, {}})), 0);
    ASSERT_EQ(code(send(dji::ControlAuthorityRequest{true})), 0x0002);
    dji::BroadcastFrequency f;
    f.codes.fill(static_cast<std::uint8_t>(dji::FrequencyCode::keep));
    f.codes[6] = static_cast<std::uint8_t>(dji::FrequencyCode::hz50);
    f.codes[11] = static_cast<std::uint8_t>(dji::FrequencyCode::hz10);  // control device
    ASSERT_EQ(code(send(f)), 0);
  }
  //! |B| / |B_earth| - 1 of a field.
  double relative_departure(const Eigen::Vector3d& b) const {
    return b.norm() / mag.field_ned_gauss.norm() - 1.0;
  }
  //! The disturbance along body down that makes the level field's magnitude
  //! depart by `k` (geometry: |B + d e_z| = (1 + k) |B|).
  double disturbance_for(double k) const {
    const Eigen::Vector3d b = expected_field_gauss(false);
    const double bz = b.z(), b2 = b.squaredNorm();
    const double target2 = std::pow((1.0 + k) * mag.field_ned_gauss.norm(), 2);
    return -bz + std::sqrt(bz * bz + target2 - b2);
  }
};

TEST(FaultOnTheWire, CompassDisturbanceBelowTheThresholdKeepsAuthorityAndItem6CarriesTheField) {
  N1OnOde n1;
  n1.activate_obtain_and_broadcast_magnetometer();
  const double t0 = n1.t_s() + 0.5;
  const double d = n1.disturbance_for(0.5 * n1.mag.disturbance_threshold);
  n1.schedule("  - {device: mav1/fc, kind: compass_failsafe, at_s: " + std::to_string(t0) +
                  ", duration_s: 3, field_gauss: " + std::to_string(d) + "}\n",
              d);
  n1.run(4.0);
  EXPECT_FALSE(n1.fc->compass_failsafe());
  EXPECT_TRUE(n1.fc->has_authority());
  EXPECT_TRUE(n1.pushes<dji::LostAuthority>().empty());
  EXPECT_EQ(n1.fc->counters().compass_failsafes, 0U);
  // Item 6 against the truth: Earth field at the true attitude + hard iron + disturbance.
  const double sigma_gauss = n1.mag.noise_density_gauss_sqrt_hz / std::sqrt(1e-3);
  const double scale = n1.params.magnetometer_counts_per_gauss;
  Eigen::Vector3d sum_error = Eigen::Vector3d::Zero();
  int samples = 0, disturbed_samples = 0;
  for (const auto& [fd, frame] : n1.pushes<dji::FlightData>()) {
    if (!fd.has(dji::BroadcastItem::magnetometer)) continue;
    const Eigen::Vector3d measured(fd.magnetometer.x / scale, fd.magnetometer.y / scale,
                                   fd.magnetometer.z / scale);
    const Eigen::Vector3d error = measured - frame.expected_field_gauss;
    EXPECT_LT(error.cwiseAbs().maxCoeff(), 6 * sigma_gauss + 1.0 / scale) << frame.t_s;
    EXPECT_LT(n1.relative_departure(frame.expected_field_gauss),
              n1.mag.disturbance_threshold * 0.6);
    sum_error += error;
    ++samples;
    if (frame.t_s > t0 + 0.01 && frame.t_s < t0 + 2.99) ++disturbed_samples;
  }
  EXPECT_GE(samples, 190);  // 50 Hz for 4 s
  EXPECT_GE(disturbed_samples, 140);
  EXPECT_LT((sum_error / samples).cwiseAbs().maxCoeff(),
            4 * sigma_gauss / std::sqrt(samples) + 1e-3);
  RecordProperty("below_threshold_field_gauss", std::to_string(d));
}

TEST(FaultOnTheWire, CompassDisturbanceTripsTheFailsafeAfterTheDebounceAndItClearsAfter) {
  N1OnOde n1;
  n1.activate_obtain_and_broadcast_magnetometer();
  const double t0 = n1.t_s() + 0.5, duration_s = 4.0;
  const double d = FaultParameters::kDefaultCompassDisturbanceGauss;  // no field_gauss: default
  n1.schedule("  - {device: mav1/fc, kind: compass_failsafe, at_s: " + std::to_string(t0) +
                  ", duration_s: " + std::to_string(duration_s) + "}\n",
              d);
  EXPECT_GT(n1.relative_departure(n1.expected_field_gauss(true)), n1.mag.disturbance_threshold);
  const double debounce_s = n1.params.compass_failsafe_debounce_s;
  n1.run(t0 + debounce_s - 0.01 - n1.t_s());
  EXPECT_TRUE(n1.fc->has_authority()) << "not before the debounce";
  n1.run(0.02);
  // The 02:01 push on the wire one debounce after the disturbance started.
  const auto lost = n1.pushes<dji::LostAuthority>();
  ASSERT_EQ(lost.size(), 1U);
  EXPECT_NEAR(lost[0].second.t_s, t0 + debounce_s, 0.003);
  EXPECT_FALSE(n1.fc->has_authority());
  EXPECT_EQ(n1.code(n1.send(dji::ControlAuthorityRequest{true})), 0x0006);
  // ATTI: the computer's 2 m/s north is ignored; the MAV stays level at its height.
  const Eigen::Vector3d p_before = n1.flight.mav->state().p_world_m;
  const auto ignored_before = n1.fc->counters().movement_ignored;
  n1.command = dji::MovementControl{*dji::MovementMode::from_byte(0x48), 2.0f, 0, 0, 0};
  double max_speed_m_s = 0;
  for (int i = 0; i < 100; ++i) {
    n1.run(0.02);
    max_speed_m_s = std::max(max_speed_m_s, n1.flight.mav->state().v_world_m_s.head<2>().norm());
  }
  EXPECT_GE(n1.fc->counters().movement_ignored - ignored_before, 99U);
  EXPECT_LT(max_speed_m_s, 0.3);
  EXPECT_NEAR(n1.flight.mav->state().p_world_m.z(), p_before.z(), 0.5);
  // Broadcast: the RC is the control device.
  int control_device_items = 0;
  for (const auto& [fd, frame] : n1.pushes<dji::FlightData>()) {
    if (!fd.has(dji::BroadcastItem::control_device) || frame.t_s < lost[0].second.t_s) continue;
    ++control_device_items;
    EXPECT_FALSE(fd.control_device.onboard_authority) << frame.t_s;
  }
  EXPECT_GE(control_device_items, 15);
  // The field is consistent again from t0 + duration: refused until the recovery time.
  n1.command = dji::MovementControl{*dji::MovementMode::from_byte(0x58), 0, 0, 5.0f, 0};
  const double recovery_s = n1.params.compass_recovery_s;
  n1.run(t0 + duration_s + recovery_s - 0.1 - n1.t_s());
  EXPECT_TRUE(n1.fc->compass_failsafe());
  EXPECT_EQ(n1.code(n1.send(dji::ControlAuthorityRequest{true})), 0x0006);
  n1.run(0.15);
  EXPECT_FALSE(n1.fc->compass_failsafe());
  EXPECT_FALSE(n1.fc->has_authority()) << "authority is not given back by itself";
  EXPECT_EQ(n1.code(n1.send(dji::ControlAuthorityRequest{true})), 0x0002);
  EXPECT_EQ(n1.fc->counters().compass_failsafes, 1U);
  EXPECT_EQ(n1.fc->counters().refused_in_failsafe, 2U);
  RecordProperty("push_after_disturbance_s", std::to_string(lost[0].second.t_s - t0));
  RecordProperty("max_speed_in_atti_m_s", std::to_string(max_speed_m_s));
  RecordProperty("height_change_in_atti_m",
                 std::to_string(n1.flight.mav->state().p_world_m.z() - p_before.z()));
}

// ---- foot switches: the bridge's frames --------------------------------------------

TEST(FaultOnTheWire, FootSwitchStuckKeepsTheBitInEveryFrameWhileItLasts) {
  sensors::ContactSwitchParams switch_params;
  switch_params.bounce_duration_s = 0.0;
  sensors::ContactSwitchBank bank(switch_params, 8, 1);
  devices::FootSwitchEmulator bridge(
      devices::FootSwitchBridgeConfig::load(load_model("devices/foot_switch_bridge.yaml")));
  FaultInjector injector(schedule_of(
      "  - {device: mav1/feet, kind: foot_switch_stuck, at_s: 0.5, duration_s: 0.3, switches: [2], "
      "state: closed}\n"
      "  - {device: mav1/feet, kind: foot_switch_stuck, at_s: 1.2, duration_s: 0.3, switches: [0, "
      "7], state: open}\n"));
  injector.add_switches("mav1/feet", bank, 8);
  firmware_bridge::footswitch::Decoder decoder;
  int frames = 0;
  for (int k = 1; k <= 2000; ++k) {
    const double t = k * 1e-3;
    injector.step(t, no_heights());
    const std::uint8_t contacts = t < 1.0 ? 0x00 : 0xFF;  // touchdown at 1 s
    const auto bytes = bridge.update(t, bank.step(1e-3, contacts));
    for (auto byte : bytes) {
      const auto report = decoder.push(byte);
      if (!report) continue;
      ++frames;
      std::uint8_t expect = contacts;
      if (t >= 0.5 && t < 0.8) expect |= 0x04;
      if (t >= 1.2 && t < 1.5) expect &= static_cast<std::uint8_t>(~0x81);
      EXPECT_EQ(report->switches, expect) << t;
    }
  }
  EXPECT_GE(frames, 100);  // 50 Hz and the changes
}

// ---- payload node: CAN frames ------------------------------------------------------

struct PayloadRig {
  devices::PayloadNodeConfig config =
      devices::PayloadNodeConfig::load(load_model("devices/payload_node.yaml"));
  devices::PayloadNodeEmulator node{config};
  sensors::LidarLiteModel lidar{
      sensors::LidarLiteParams::load(load_model("sensors/lidar_lite_v3.yaml")), 4};
  sensors::ContactSwitchBank rod{{0.0, 0.0}, 1, 2};
  FaultInjector injector;
  std::vector<std::pair<double, pl::Status>> statuses;

  explicit PayloadRig(const std::string& faults) : injector(schedule_of(faults)) {
    injector.add_payload_node("mav1/payload", node);
    injector.add_lidar("mav1/lidar", lidar);
    injector.add_switches("mav1/gripper", rod, 1);
  }

  //! Runs 1 ms steps with a LIDAR sample every 20 ms at `range_m(t)`, the rod touching per
  //! `touch(t)`.
  void run(double from_s, double to_s, const std::function<double(double)>& range_m,
           const std::function<bool(double)>& touch, bool command_magnet = false) {
    std::uint8_t command_seq = 0;
    for (int k = static_cast<int>(std::lround(from_s * 1000)) + 1;
         k <= static_cast<int>(std::lround(to_s * 1000)); ++k) {
      const double t = k * 1e-3;
      injector.step(t, no_heights());
      devices::PayloadNodeInputs in;
      in.rod_switch_closed = rod.step(1e-3, touch(t) ? 1 : 0) & 1;
      if (k % 20 == 0) {
        last_ = lidar.measure(0.02, range_m(t), range_m(t));
        in.lidar_fresh = true;
      }
      in.lidar = last_;
      if (command_magnet && k % 100 == 50) {
        node.receive(t, pl::encode_magnet_command(config.ids, {command_seq++, true}));
      }
      for (const auto& f : node.update(t, in)) {
        const auto d = pl::decode(config.ids, f);
        const auto* m = std::get_if<pl::Message>(&d);
        if (m && std::holds_alternative<pl::Status>(*m))
          statuses.emplace_back(t, std::get<pl::Status>(*m));
      }
    }
  }

 private:
  sensors::LidarSample last_{};
};

TEST(FaultOnTheWire, LidarSunlightGivesValidLookingLowRangesOnlyAboveTheThreshold) {
  PayloadRig rig("  - {device: mav1/lidar, kind: lidar_sunlight, at_s: 0}\n");
  // 20 s at 4 m (below the 6 m threshold), then 20 s at 10 m.
  rig.run(
      0.0, 40.0, [](double t) { return t < 20.0 ? 4.0 : 10.0; }, [](double) { return false; });
  int low_below = 0, low_above = 0, fresh_above = 0;
  for (const auto& [t, s] : rig.statuses) {
    EXPECT_EQ(s.lidar_status, pl::LidarStatus::kOk);  // never flagged
    const bool low = s.lidar_distance_cm <= 300;
    if (t > 0.05 && t < 20.0) low_below += low;  // from the first sample on
    if (t > 20.1 && s.lidar_fresh) {
      low_above += low;
      ++fresh_above;
      if (low) {
        EXPECT_GE(s.lidar_distance_cm, 30);
      }
    }
  }
  EXPECT_EQ(low_below, 0);
  // 5 false returns per second of the 50 Hz samples over 20 s: about 100 (Poisson, 4 sigma 40).
  EXPECT_GT(low_above, 60);
  EXPECT_LT(low_above, 140);
  EXPECT_GT(fresh_above, 900);
}

TEST(FaultOnTheWire, LidarNoReturnReportsStatusNoReturnAndTheNoReturnDistance) {
  PayloadRig rig("  - {device: mav1/lidar, kind: lidar_no_return, at_s: 1.0, duration_s: 1.0}\n");
  rig.run(
      0.0, 3.0, [](double) { return 3.0; }, [](double) { return false; });
  int none = 0;
  for (const auto& [t, s] : rig.statuses) {
    const bool in_fault = t > 1.03 && t < 2.0;  // the first sample after the start
    if (in_fault) {
      EXPECT_EQ(s.lidar_status, pl::LidarStatus::kNoReturn) << t;
      EXPECT_EQ(s.lidar_distance_cm, 1) << t;
      ++none;
    }
    if ((t > 0.03 && t < 1.0) || t > 2.03) {
      EXPECT_EQ(s.lidar_status, pl::LidarStatus::kOk) << t;
      EXPECT_NEAR(s.lidar_distance_cm, 300, 20) << t;
    }
  }
  EXPECT_GT(none, 90);
}

TEST(FaultOnTheWire, RodSwitchStuckHoldsTheStatusFlag) {
  PayloadRig rig(
      "  - {device: mav1/gripper, kind: rod_switch_stuck, at_s: 1.0, duration_s: 1.0, "
      "state: closed}\n"
      "  - {device: mav1/gripper, kind: rod_switch_stuck, at_s: 3.0, duration_s: 1.0, "
      "state: open}\n");
  // The rod touches a disk from 2.5 s on.
  rig.run(
      0.0, 5.0, [](double) { return 1.0; }, [](double t) { return t >= 2.5; });
  for (const auto& [t, s] : rig.statuses) {
    const bool expect = (t >= 1.0 && t < 2.0) || (t >= 2.5 && !(t >= 3.0 && t < 4.0));
    EXPECT_EQ(s.rod_switch_closed, expect) << t;
  }
}

TEST(FaultOnTheWire, CanBusOffSilencesTheNodeAndItsMagnetTimesOut) {
  PayloadRig rig("  - {device: mav1/payload, kind: can_bus_off, at_s: 1.0, duration_s: 1.0}\n");
  rig.run(
      0.0, 3.0, [](double) { return 1.0; }, [](double) { return false; }, true);
  std::optional<std::uint8_t> last_before;
  std::optional<pl::Status> first_after;
  for (const auto& [t, s] : rig.statuses) {
    EXPECT_FALSE(t >= 1.0 && t < 2.0) << "a status on the bus while bus-off at " << t;
    if (t < 1.0) last_before = s.sequence;
    if (t >= 2.0 && !first_after) first_after = s;
  }
  ASSERT_TRUE(last_before && first_after);
  // 100 statuses made and lost meanwhile: the host sees the gap in the sequence.
  EXPECT_EQ(static_cast<std::uint8_t>(first_after->sequence - *last_before), 101);
  // No magnet command reached it for 1 s: its 0.5 s command timeout switched the magnet off.
  EXPECT_FALSE(first_after->magnet_on);
  EXPECT_TRUE(first_after->command_timeout);
  EXPECT_GT(rig.node.counters().dropped_bus_off, 100u);
}

// ---- physics: motors, magnets, wind -------------------------------------------------

TEST(FaultOnTheWire, MotorFailureTipsTheMavAndTheBroadcastShowsIt) {
  vehicle::test::Flight f;
  f.hover_at(5.0);
  firmware_bridge::field_frame::FieldFrame field({24.4, 54.6, 10.0}, 0.0);
  aircraft::FcVehicleAdapter adapter(*f.mav, field, f.world->time_s());
  const double t0 = f.world->time_s();
  FaultInjector injector(schedule_of("  - {device: mav1/motors, kind: motor_failure, at_s: " +
                                     std::to_string(t0 + 0.5) + ", rotor: 0, thrust_scale: 0}\n"));
  injector.add_vehicle("mav1", *f.mav);
  double max_tilt_deg = 0.0, max_descent_m_s = 0.0;
  f.fly(vehicle::test::Flight::height_setpoint(5.0), 2.0, true, [&] {
    injector.step(f.world->time_s(), no_heights());
    adapter.update(f.world->time_s());
    const auto s = adapter.state();  // what the N1 broadcasts
    const Eigen::Vector3d down_body = s.q_ground_body.conjugate() * Eigen::Vector3d::UnitZ();
    if (f.world->time_s() < t0 + 0.5) {
      EXPECT_GT(f.mav->rotor_thrust_n(0), 1.0);
      EXPECT_LT(std::acos(down_body.z()) * 180 / std::numbers::pi, 5.0);
      return;
    }
    EXPECT_EQ(f.mav->rotor_thrust_n(0), 0.0);
    max_tilt_deg = std::max(
        max_tilt_deg, std::acos(std::clamp(down_body.z(), -1.0, 1.0)) * 180 / std::numbers::pi);
    max_descent_m_s = std::max(max_descent_m_s, s.v_ground_m_s.z());
  });
  EXPECT_GT(max_tilt_deg, 30.0);  // a quad with a dead rotor cannot hold its attitude
  RecordProperty("max_tilt_deg", std::to_string(max_tilt_deg));
  RecordProperty("max_descent_m_s", std::to_string(max_descent_m_s));
}

TEST(FaultOnTheWire, WeakMagnetScalesTheFootMagnetPull) {
  vehicle::test::Flight f;
  const double thickness = 0.02;
  dGeomID plate = dCreateBox(f.world->ode_space(), 2.0, 2.0, thickness);
  dGeomSetPosition(plate, 0, 0, 0.5 * thickness);
  f.world->add_geom(plate, "steel_plate", f.world->add_material({"steel", 0.6, true}), -1);
  dBodySetPosition(f.mav->ode_body(), 0, 0,
                   thickness + vehicle::test::standing_height_m(f.params) + 0.001);
  f.mav->set_magnets(true);
  FaultInjector injector(
      schedule_of("  - {device: mav1/feet, kind: weak_magnet, at_s: 0.5, force_scale: 0.25}\n"));
  injector.add_vehicle("mav1", *f.mav);
  auto total = [&] {
    double sum = 0.0;
    for (int i = 0; i < 4; ++i) sum += f.mav->magnet_force_n(i);
    return sum;
  };
  f.fly({}, 0.4, false, [&] { injector.step(f.world->time_s(), no_heights()); });
  const double nominal = f.params.feet.magnet_force_total_n;
  EXPECT_NEAR(total(), nominal, 0.01 * nominal);
  f.fly({}, 0.3, false, [&] { injector.step(f.world->time_s(), no_heights()); });
  EXPECT_NEAR(total(), 0.25 * nominal, 0.01 * nominal);
}

// The gripper's electromagnet (the pull by gap under a scale is checked against
// its formula in tests/rig_payload): the fault binds to <id>/gripper and sets the
// scale while it lasts, overlapping faults multiplying.
TEST(FaultOnTheWire, WeakMagnetOnTheGripperScalesItsForceWhileItLasts) {
  vehicle::test::Flight f;
  const auto layout = load_model("vehicles/picking_payload.yaml");
  const auto pivot = layout.child("gripper").numbers("pivot_p_body_m", 3);
  payload::Gripper gripper(*f.world, f.mav->ode_body(), {pivot[0], pivot[1], pivot[2]},
                           payload::GripperParams::load(load_model("devices/gripper.yaml")), "mav1",
                           vehicle::test::standing_height_m(f.params) + pivot[2]);
  FaultInjector injector(schedule_of(
      "  - {device: mav1/gripper, kind: weak_magnet, at_s: 0.5, duration_s: 1.0, force_scale: "
      "0.4}\n"
      "  - {device: mav1/gripper, kind: weak_magnet, at_s: 1.0, duration_s: 0.2, force_scale: "
      "0.5}\n"));
  injector.add_gripper("mav1/gripper", gripper);
  EXPECT_TRUE(injector.unbound().empty());
  for (int k = 1; k <= 2000; ++k) {
    f.world->step();
    const double t = f.world->time_s();
    injector.step(t, no_heights());
    bool near_an_edge = false;  // a step either way of a start or an end
    for (double edge : {0.5, 1.0, 1.2, 1.5})
      near_an_edge = near_an_edge || std::abs(t - edge) < 1.5e-3;
    if (near_an_edge) continue;
    const double expect = t >= 1.0 && t < 1.2 ? 0.2 : t >= 0.5 && t < 1.5 ? 0.4 : 1.0;
    ASSERT_NEAR(gripper.magnet_force_scale(), expect, 1e-12) << t;
  }
}

TEST(FaultOnTheWire, WindGustRisesAsOneMinusCosineAndEnds) {
  auto params = world::WorldParams::load_default((test::source_dir() / "models").string());
  params.wind.steady_world_m_s = {2.0, 0.0, 0.0};
  params.wind.gust_std_horizontal_m_s = 0.0;
  params.wind.gust_std_vertical_m_s = 0.0;
  world::WindModel wind(params.wind, 1);
  FaultInjector injector(
      schedule_of("  - {device: world/wind, kind: wind_gust, at_s: 1.0, duration_s: 3.0, "
                  "gust_world_m_s: [0, 6, 0], rise_time_s: 2.0}\n"));
  injector.add_wind(wind);
  for (int k = 1; k <= 5000; ++k) {
    const double t = k * 1e-3;
    wind.step(1e-3);
    injector.step(t, no_heights());
    const Eigen::Vector3d w = wind.wind_world_m_s();
    EXPECT_NEAR(w.x(), 2.0, 1e-12);
    if (k == 999) {
      EXPECT_NEAR(w.y(), 0.0, 1e-12);
    }
    if (k == 2000) {
      EXPECT_NEAR(w.y(), 3.0, 1e-9);
    }  // half way up the 1-cos rise
    if (k == 3500) {
      EXPECT_NEAR(w.y(), 6.0, 1e-9);
    }
    if (k == 4001) {
      EXPECT_NEAR(w.y(), 0.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace rig::faults
