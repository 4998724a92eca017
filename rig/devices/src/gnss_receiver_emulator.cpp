#include "rig/devices/gnss_receiver_emulator.hpp"

#include <stdexcept>

#include "firmware_bridge/gnss/nmea.hpp"
#include "firmware_bridge/gnss/ubx.hpp"

namespace rig::devices {

namespace gnss = firmware_bridge::gnss;

GnssReceiverConfig GnssReceiverConfig::load(const firmware_bridge::params::ParameterNode& n) {
  GnssReceiverConfig c;
  c.rate_hz = n.number("rate_hz", 0.1, 25.0);
  c.baud_rate = static_cast<std::uint32_t>(n.integer("baud_rate", 1200, 4'000'000));
  c.output_nmea = n.boolean("output_nmea");
  c.output_ubx = n.boolean("output_ubx");
  c.talker = n.choice("talker", {"GP", "GN", "GL", "GA", "GB"});
  c.leap_seconds = static_cast<int>(n.integer("leap_seconds", 0, 60));
  return c;
}

GnssReceiverEmulator::GnssReceiverEmulator(GnssReceiverConfig config) : config_(std::move(config)) {
  if (!(config_.rate_hz > 0.0)) throw std::invalid_argument("GnssReceiverEmulator: rate_hz <= 0");
}

std::vector<std::uint8_t> GnssReceiverEmulator::make_epoch(const gnss::GnssFix& fix) const {
  std::vector<std::uint8_t> out;
  if (config_.output_nmea) {
    std::string text =
        gnss::encode_rmc(fix, config_.talker) + gnss::encode_vtg(fix, config_.talker) +
        gnss::encode_gga(fix, config_.talker) + gnss::encode_gsa(fix, config_.talker);
    for (const auto& s : gnss::encode_gsv(fix, config_.talker)) text += s;
    out.assign(text.begin(), text.end());
  }
  if (config_.output_ubx) {
    const auto pvt = gnss::encode_nav_pvt(gnss::nav_pvt_from_fix(fix, config_.leap_seconds));
    out.insert(out.end(), pvt.begin(), pvt.end());
  }
  return out;
}

std::optional<std::vector<std::uint8_t>> GnssReceiverEmulator::update(double t_s,
                                                                      const gnss::GnssFix& fix) {
  const double period_s = 1.0 / config_.rate_hz;
  if (next_epoch_s_ && t_s < *next_epoch_s_) return std::nullopt;
  // Stay on the epoch grid; if the caller fell behind by more than a period, restart it.
  next_epoch_s_ = (next_epoch_s_ && t_s < *next_epoch_s_ + period_s) ? *next_epoch_s_ + period_s
                                                                     : t_s + period_s;
  ++epochs_;
  return make_epoch(fix);
}

gnss::GnssFix gnss_fix_from_measurement(const rig::sensors::GnssMeasurement& m,
                                        const gnss::LocalTangentFrame& frame,
                                        double geoid_separation_m, std::int64_t utc_time_ns) {
  gnss::GnssFix f;
  f.utc_time_ns = utc_time_ns;
  f.time_valid = true;
  if (!m.has_fix) return f;
  const gnss::Geodetic g = frame.to_geodetic({m.p_ned_m.x(), m.p_ned_m.y(), m.p_ned_m.z()});
  f.fix_type = gnss::FixType::kFix3D;
  f.latitude_deg = g.latitude_deg;
  f.longitude_deg = g.longitude_deg;
  f.altitude_msl_m = g.height_m - geoid_separation_m;
  f.geoid_separation_m = geoid_separation_m;
  f.vel_north_m_s = m.v_ned_m_s.x();
  f.vel_east_m_s = m.v_ned_m_s.y();
  f.vel_down_m_s = m.v_ned_m_s.z();
  f.satellites_used = m.satellites_used;
  f.hdop = m.hdop;
  f.vdop = m.vdop;
  f.pdop = m.pdop;
  f.horizontal_accuracy_m = m.horizontal_accuracy_m;
  f.vertical_accuracy_m = m.vertical_accuracy_m;
  // PRNs 1..n used and in view, spread over the sky; gpsd and drivers only count them.
  for (int i = 0; i < m.satellites_used; ++i) {
    const auto prn = static_cast<std::uint16_t>(i + 1);
    if (i < 12) f.used_prns.push_back(prn);
    f.in_view.push_back({prn, static_cast<std::int16_t>(15 + (i * 37) % 70),
                         static_cast<std::uint16_t>((i * 83) % 360),
                         static_cast<std::int16_t>(30 + (i * 7) % 18)});
  }
  return f;
}

}  // namespace rig::devices
