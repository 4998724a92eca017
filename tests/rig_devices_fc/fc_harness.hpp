#pragma once
// Drives the emulator against the kinematic vehicle at 1 kHz of simulated
// time, and plays the onboard computer's side of the wire with the codec.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <vector>

#include "firmware_bridge/dji/messages.hpp"
#include "firmware_bridge/dji/parser.hpp"
#include "kinematic_vehicle.hpp"
#include "rig/devices/flight_controller_emulator.hpp"

namespace rig::devices::testing {

namespace dji = firmware_bridge::dji;

inline FlightControllerParams model_params() {
  const char* src = std::getenv("HILRIG_SOURCE_DIR");
  const std::filesystem::path root = src ? src : HILRIG_TEST_SOURCE_DIR;
  return FlightControllerParams::load_file(root / "models/devices/flight_controller.yaml");
}

inline constexpr std::uint32_t kAppId = 1050123;
inline constexpr const char* kAppKey =
    "8d6a2b0e1f3c4d5e6a7b8c9d0e1f2a3b4c5d6e7f8091a2b3c4d5e6f708192a3b";

struct Received {
  dji::FrameHeader header;
  std::vector<std::uint8_t> data;
  std::int64_t t_ns = 0;
};

struct FcHarness {
  KinematicVehicle vehicle;
  FlightControllerParams params = model_params();
  FlightControllerEmulator fc;
  std::int64_t t_ns = 0;
  std::uint16_t seq = 0;
  dji::FrameParser parser;
  std::vector<Received> rx;

  explicit FcHarness(FlightControllerScenario scenario = default_scenario())
      : fc(params, scenario, vehicle) {}

  static FlightControllerScenario default_scenario() {
    FlightControllerScenario s;
    s.app_id = kAppId;
    s.app_key_hex = kAppKey;
    return s;
  }

  //! Sends a request on `session`; returns its SEQ.
  template <typename M>
  std::uint16_t send(const M& m, std::uint8_t session = 2,
                     dji::Encryption enc = dji::Encryption::none,
                     const dji::AesEcb* key = nullptr) {
    const std::uint16_t s = seq++;
    const auto f = dji::make_message(dji::FrameHeader{session, false, enc, s}, m, key);
    fc.receive(f.view(), t_ns);
    return s;
  }

  //! Runs `seconds` of simulated time in 1 ms steps.
  void run(double seconds) {
    const auto steps = static_cast<int>(seconds * 1000.0 + 0.5);
    std::vector<TimedBytes> out;
    for (int i = 0; i < steps; ++i) {
      t_ns += 1'000'000;
      vehicle.step(1e-3);
      fc.step(t_ns);
      out.clear();
      fc.pop_due(t_ns, out);
      for (const auto& o : out) {
        parser.feed(o.bytes, [&](const dji::FrameView& v) {
          rx.push_back({v.header, {v.data.begin(), v.data.end()}, o.t_ns});
        });
      }
    }
  }

  //! The ACK for `request_seq`, if it arrived.
  std::optional<Received> ack(std::uint16_t request_seq) const {
    for (const auto& r : rx) {
      if (r.header.is_ack && r.header.seq == request_seq) return r;
    }
    return std::nullopt;
  }
  //! The u16 ACK code for `request_seq` (after running 5 ms); -1 if none.
  int code(std::uint16_t request_seq) {
    run(0.005);
    const auto a = ack(request_seq);
    if (!a) return -1;
    const auto c = dji::AckCode::decode(a->data);
    return c ? c->code : -2;
  }
  //! Decoded pushes of type M.
  template <typename M>
  std::vector<std::pair<M, std::int64_t>> pushes() const {
    std::vector<std::pair<M, std::int64_t>> out;
    for (const auto& r : rx) {
      if (r.header.is_ack || r.data.size() < 2) continue;
      const auto m = dji::decode_message(r.data[0], r.data[1],
                                         std::span<const std::uint8_t>(r.data).subspan(2));
      if (m && std::holds_alternative<M>(*m)) out.emplace_back(std::get<M>(*m), r.t_ns);
    }
    return out;
  }
  //! Last flight status broadcast.
  std::optional<std::uint8_t> last_status() const {
    const auto b = pushes<dji::FlightData>();
    for (auto it = b.rbegin(); it != b.rend(); ++it) {
      if (it->first.has(dji::BroadcastItem::flight_status)) return it->first.flight_status;
    }
    return std::nullopt;
  }

  //! Version query, activation, obtain control; asserts each succeeds.
  void activate_and_obtain() {
    send(dji::VersionQuery{});
    ASSERT_EQ(code(send(dji::ActivateRequest{kAppId, 2, 0x03010A00, {}})), 0);
    ASSERT_EQ(code(send(dji::ControlAuthorityRequest{true})), 0x0002);
  }
};

}  // namespace rig::devices::testing
