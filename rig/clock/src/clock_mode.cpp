#include "rig/clock/clock_mode.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rig::clock {

ClockMode ClockMode::parse(std::string_view text) {
  if (text == "lockstep") return {ClockKind::kLockstep, 1.0};
  if (text == "realtime") return {ClockKind::kRealtime, 1.0};
  constexpr std::string_view prefix = "scaled:";
  if (text.substr(0, prefix.size()) == prefix) {
    const std::string number(text.substr(prefix.size()));
    std::size_t used = 0;
    double n = 0.0;
    try {
      n = std::stod(number, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == number.size() && !number.empty() && std::isfinite(n) && n > 0.0) {
      return {ClockKind::kScaled, n};
    }
  }
  throw std::invalid_argument("clock mode '" + std::string(text) +
                              "': expected lockstep, realtime or scaled:N with N > 0");
}

std::string ClockMode::to_string() const {
  switch (kind) {
    case ClockKind::kLockstep:
      return "lockstep";
    case ClockKind::kRealtime:
      return "realtime";
    case ClockKind::kScaled: {
      std::ostringstream s;
      s << "scaled:" << scale;
      return s.str();
    }
  }
  return "lockstep";
}

}  // namespace rig::clock
