#pragma once
// A deterministic synthetic recording shared by the rig_record tests and the
// mcap_test_writer program: three JSON channels at 100, 50 and 10 Hz stepped
// on a 10 ms simulated clock, the way a lockstep run calls the recorder.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "rig/record/recorder.hpp"

namespace rig::record::testing {

inline constexpr std::uint64_t kStepNs = 10'000'000;  // 10 ms

struct SyntheticChannels {
  ChannelId truth, broadcast, events;
};

inline SyntheticChannels add_synthetic_channels(Recorder& rec) {
  const char* pose_schema =
      R"({"type":"object","properties":{"t_s":{"type":"number"},"p_world_m":{"type":"array","items":{"type":"number"}}}})";
  const char* event_schema =
      R"({"type":"object","properties":{"t_s":{"type":"number"},"state":{"type":"string"}}})";
  SyntheticChannels c{};
  c.truth = rec.add_channel("/truth/mav1", "rig.Pose", pose_schema);
  c.broadcast = rec.add_channel("/fc/mav1/broadcast", "rig.Pose", pose_schema);
  c.events = rec.add_channel("/mission/mav1/events", "rig.MissionEvent", event_schema);
  return c;
}

inline std::string pose_json(std::uint64_t t_ns, double phase) {
  const double t = static_cast<double>(t_ns) * 1e-9;
  char buf[160];
  std::snprintf(buf, sizeof buf, R"({"t_s":%.3f,"p_world_m":[%.6f,%.6f,%.6f]})", t,
                20.0 * std::sin(0.3 * t + phase), 10.0 * std::sin(0.6 * t + phase), 5.0);
  return buf;
}

//! Writes everything of step `step` (simulated time step * 10 ms), then advances the clock.
inline void write_synthetic_step(Recorder& rec, const SyntheticChannels& c, std::uint64_t step) {
  const std::uint64_t t_ns = step * kStepNs;
  rec.write(c.truth, t_ns, t_ns, pose_json(t_ns, 0.0));
  if (step % 2 == 0) rec.write(c.broadcast, t_ns, t_ns, pose_json(t_ns, 0.01));
  if (step % 10 == 0) {
    rec.write(c.events, t_ns, t_ns,
              R"({"t_s":)" + std::to_string(step / 100) + R"(,"state":"step)" +
                  std::to_string(step) + "\"}");
  }
  rec.advance_to(t_ns + kStepNs);
}

//! Messages written by steps [0, steps) on each channel.
struct SyntheticCounts {
  std::uint64_t truth, broadcast, events;
};
inline SyntheticCounts synthetic_counts(std::uint64_t steps) {
  return {steps, (steps + 1) / 2, (steps + 9) / 10};
}

}  // namespace rig::record::testing
