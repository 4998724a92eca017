#pragma once
// The base station's GNSS correction on board: datagrams from the corrections
// socket are decoded and held; at each control step the newest is adopted, and
// while the last `correcting` message is younger than the stale timeout (in
// flight-controller time) its offset, rotated into the field frame, is
// subtracted from the GNSS-derived horizontal position. The height comes from
// the barometer and is left alone.
//
// A new offset is not applied as a step: it is blended in linearly over `blend_s` from
// the offset in effect when it was adopted (the atmosphere behind it drifts about
// 0.2 m per second, so each 1 Hz correction moves the position by as much at once; a
// visual servo low over a disk, between two sightings, saw its target jump by that).
// The first offset after none, or after a stale one, applies at once.
//
// Determinism: what a step sees must not depend on when, in wall time, a
// datagram was read (loopback UDP can trail the flight controller's pty under
// load). So corrections are adopted only at the first control step of each
// `adopt_grid_s` cell of flight-controller time, which hides a late delivery of
// up to a cell; and positions of the past (a camera frame's exposure) take the
// offset that was in effect at their own time (offset_field_at), not the one in
// effect when their broadcast happened to be read.
// Parameters: models/autonomy/onboard.yaml (gnss_correction).

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "autonomy/planning/mpc.hpp"
#include "firmware_bridge/field_frame/field_frame.hpp"
#include "firmware_bridge/telemetry/gnss_correction.hpp"

namespace autonomy::app {

struct GnssCorrectionParams {
  double stale_timeout_s = 3.0;           //!< drop the correction after this long without one [s]
  double max_field_mismatch_m = 1.0;      //!< refuse another field centre beyond this [m]
  double max_bearing_mismatch_deg = 1.0;  //!< refuse another field x bearing beyond this [deg]
  double adopt_grid_s = 0.25;             //!< adopt at the first step of each such cell [s]
  double blend_s = 0.0;                   //!< a new offset is blended in over this long [s]
  //! Reads the gnss_correction map of models/autonomy/onboard.yaml.
  static GnssCorrectionParams load(const std::filesystem::path& onboard_yaml);
};

struct GnssCorrectionCounters {
  std::uint64_t datagrams = 0;       //!< datagrams received
  std::uint64_t malformed = 0;       //!< not a correction message (decoder error)
  std::uint64_t wrong_field = 0;     //!< announced another field frame
  std::uint64_t out_of_order = 0;    //!< sample time not newer than the last adopted
  std::uint64_t not_correcting = 0;  //!< status surveying or no_fix
  std::uint64_t adopted = 0;         //!< correcting messages adopted at a step
  std::uint64_t starts = 0;          //!< times the correction began to apply
  std::uint64_t stops = 0;           //!< times it stopped (stale)
};

class GnssCorrection {
 public:
  enum class Change : std::uint8_t { none, started, stopped };

  GnssCorrection(GnssCorrectionParams params,
                 const firmware_bridge::field_frame::FieldFrame& field);

  //! A datagram from the corrections socket; held until the next step().
  void on_datagram(std::span<const std::uint8_t> datagram);
  //! Control step at flight-controller time `t_s`: adopts what arrived, checks staleness.
  Change step(double t_s);
  //! The correction applies now.
  bool active() const { return active_; }
  //! The offset subtracted from the position [m, field frame x, y]; zero when inactive.
  Eigen::Vector2d offset_field_m() const;
  //! Subtracts the offset from `mav`'s horizontal position.
  void apply(planning::MavState& mav) const;
  //! The offset in effect at flight-controller time `t_s` (zero if none was, or it was
  //! stale then); remembers the last few seconds of adoptions.
  Eigen::Vector2d offset_field_at(double t_s) const;
  //! Why the last datagram was refused, for logs.
  const std::string& last_error() const { return last_error_; }
  const GnssCorrectionCounters& counters() const { return counters_; }
  const GnssCorrectionParams& params() const { return params_; }

 private:
  GnssCorrectionParams params_;
  const firmware_bridge::field_frame::FieldFrame& field_;
  std::optional<firmware_bridge::telemetry::GnssCorrectionMessage> pending_;
  std::optional<double> last_t_utc_s_;
  std::optional<double> adopted_at_s_;
  double last_step_s_ = 0;
  std::optional<long> last_grid_cell_;
  struct Adoption {
    double t_s;
    Eigen::Vector2d from_field_m;  //!< the offset in effect when it was adopted
    Eigen::Vector2d offset_field_m;
    Eigen::Vector2d at(double t_s, double blend_s) const;
  };
  std::deque<Adoption> adoptions_;  // oldest first
  bool active_ = false;
  std::string last_error_;
  GnssCorrectionCounters counters_;
};

}  // namespace autonomy::app
