#pragma once
// Three-axis trajectories: each axis time-optimal on its own, all axes
// synchronised to the slowest (paper Sec. 5.2), and interception of a target
// moving at constant velocity.

#include <array>
#include <cstddef>

#include "autonomy/planning/axis.hpp"
#include "autonomy/planning/result.hpp"

namespace autonomy::planning {

constexpr std::size_t kAxes = 3;  //!< x, y, z

//! Per-axis states of the three axes.
struct State3 {
  std::array<AxisState, kAxes> axis{};  //!< x, y, z
};

//! Per-axis limits of the three axes.
struct Limits3 {
  std::array<AxisLimits, kAxes> axis{};  //!< x, y, z
};

//! How a three-axis trajectory was planned.
enum class PlanMode {
  kTimeOptimal,   //!< every axis as fast as it can, arriving at different times
  kSynchronized,  //!< every axis arrives when the slowest does
  kIntercept,     //!< synchronised arrival at a target moving at constant velocity
};

//! A planned three-axis trajectory.
struct Trajectory {
  std::array<AxisProfile, kAxes> axes{};  //!< one profile per axis
  double duration = 0.0;                  //!< arrival time of the last axis [s]
  bool synchronized = false;              //!< all axes arrive at `duration`

  //! State of every axis at time t [s].
  State3 state_at(double t) const;
};

//! Every axis time-optimal on its own.
Status plan_time_optimal(const State3& start, const State3& target, const Limits3& limits,
                         Trajectory& out);

//! All axes arrive together; the faster ones get a lowered cruise velocity
//! (or hold an acceleration below its limit). If the slowest axis's duration
//! falls into a blocked interval of another axis (durations it cannot take,
//! e.g. too long to stop short and too short to overshoot and come back), the
//! common duration is raised past it; kSyncInfeasible (with `out` holding the
//! unsynchronised trajectory) only if no common duration is found.
Status plan_synchronized(const State3& start, const State3& target, const Limits3& limits,
                         Trajectory& out);

//! Meets a target that is at `target_position` now and moves at the constant
//! `target_velocity`, arriving with its velocity (and zero acceleration) as
//! early as the limits allow; axes synchronised. Solved in the target's frame,
//! where the velocity limits shift by the target velocity.
Status plan_intercept(const State3& start, const std::array<double, kAxes>& target_position,
                      const std::array<double, kAxes>& target_velocity, const Limits3& limits,
                      Trajectory& out);

}  // namespace autonomy::planning
