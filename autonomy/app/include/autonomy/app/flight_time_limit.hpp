#pragma once
// A safety net independent of the mission: the battery and the rules bound a
// flight. The flight starts at the first control step that sees the aircraft in
// the air; once it has lasted longer than the limit, the program asks the
// flight controller to land and flies no mission any more.

#include <optional>

#include "autonomy/missions/mission_io.hpp"

namespace autonomy::app {

class FlightTimeLimit {
 public:
  //! `max_flight_time_s`: the longest flight [s].
  explicit FlightTimeLimit(double max_flight_time_s) : max_flight_time_s_(max_flight_time_s) {}

  //! At the start of a step at `t_s`: true once, at the first step past the limit.
  bool exceeded(double t_s) {
    if (!airborne_since_s_ || landing_ || t_s - *airborne_since_s_ <= max_flight_time_s_)
      return false;
    landing_ = true;
    return true;
  }
  //! True from the step the limit was exceeded on: the flight controller's landing flies.
  bool landing() const { return landing_; }
  //! At the end of a step: the flight controller's status it saw.
  void observe(double t_s, missions::FcStatus status) {
    if (status == missions::FcStatus::in_air && !airborne_since_s_) airborne_since_s_ = t_s;
  }
  double max_flight_time_s() const { return max_flight_time_s_; }

 private:
  double max_flight_time_s_;
  std::optional<double> airborne_since_s_;
  bool landing_ = false;
};

}  // namespace autonomy::app
