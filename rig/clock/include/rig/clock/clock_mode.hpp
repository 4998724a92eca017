#pragma once
// Clock modes of the rig: `lockstep` (as fast as the CPUs allow, deterministic,
// the autonomy's replies awaited each control period), `realtime` (paced by the
// wall clock for the HIL bench), `scaled:N` (paced at N times real time).

#include <string>
#include <string_view>

namespace rig::clock {

enum class ClockKind { kLockstep, kRealtime, kScaled };

struct ClockMode {
  ClockKind kind = ClockKind::kLockstep;  //!< the mode
  double scale = 1.0;                     //!< simulated seconds per wall second (paced modes)

  //! Parses "lockstep", "realtime" or "scaled:N" (N > 0); throws std::invalid_argument
  //! naming the text and the accepted forms.
  static ClockMode parse(std::string_view text);
  //! The text form parse() accepts.
  std::string to_string() const;
  //! True when the clock sleeps to follow the wall clock.
  bool paced() const { return kind != ClockKind::kLockstep; }
};

}  // namespace rig::clock
