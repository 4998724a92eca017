#include "rig/sensors/navigation_sensors.hpp"

namespace rig::sensors {

using firmware_bridge::params::ParameterNode;

NavigationSensorParams NavigationSensorParams::load(const std::filesystem::path& dir) {
  NavigationSensorParams p;
  const auto gnss = ParameterNode::load_file(dir / "gnss.yaml");
  p.atmosphere = GnssAtmosphereParams::load(gnss.child("atmosphere"));
  p.receiver = GnssReceiverParams::load(gnss.child("receiver"));
  p.barometer = BarometerParams::load(ParameterNode::load_file(dir / "barometer.yaml"));
  const auto fused = ParameterNode::load_file(dir / "fused_navigation.yaml");
  p.fused = FusedNavigationParams::load(fused);
  p.gnss_epoch_rate_hz = fused.number("gnss_epoch_rate_hz", 0.1, 100.0);
  return p;
}

NavigationSensors::NavigationSensors(const NavigationSensorParams& p,
                                     GnssAtmosphericError& atmosphere, std::uint64_t seed)
    : atmosphere_(atmosphere),
      receiver_(p.receiver, seed),
      barometer_(p.barometer, seed ^ 0x5bd1e995ULL),
      fused_(p.fused, seed ^ 0xc2b2ae3d27d4eb4fULL),
      epoch_period_s_(1.0 / p.gnss_epoch_rate_hz) {}

const FusedNavigation& NavigationSensors::step(double t_s, const NavigationSensorTruth& truth) {
  const double dt_s = started_ ? t_s - t_s_ : 0.0;
  if (started_ && dt_s <= 0.0) return estimate_;
  atmosphere_.advance_to(t_s);
  std::optional<GnssMeasurement> gnss;
  if (!started_ || t_s - last_epoch_s_ >= epoch_period_s_ - 1e-9) {
    const double epoch_dt_s = started_ ? t_s - last_epoch_s_ : epoch_period_s_;
    gnss = receiver_.step(epoch_dt_s, truth.state.p_ned_m, truth.state.v_ned_m_s,
                          atmosphere_.error_ned_m());
    last_epoch_s_ = t_s;
  }
  const BarometerSample baro =
      barometer_.step(dt_s, truth.altitude_m, truth.height_agl_m, truth.rotors_on);
  estimate_ = fused_.step(dt_s, truth.state, gnss, baro);
  t_s_ = t_s;
  started_ = true;
  return estimate_;
}

}  // namespace rig::sensors
