#include "firmware_bridge/gnss/nmea.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace firmware_bridge::gnss {

namespace {

constexpr double kKnotToMS = 1852.0 / 3600.0;
constexpr std::int64_t kNsPerCs = 10'000'000;
constexpr std::int64_t kNsPerS = 1'000'000'000;

std::string format(const char* fmt, auto... args) {
  char buf[160];
  const int n = std::snprintf(buf, sizeof buf, fmt, args...);
  return std::string(buf, n < 0 ? 0 : static_cast<std::size_t>(n));
}

bool has_position(const GnssFix& f) {
  return f.fix_type != FixType::kNoFix && f.fix_type != FixType::kTimeOnly;
}

//! Time rounded down to centiseconds, as the wire carries it.
UtcFields wire_time(const GnssFix& f) {
  const std::int64_t t = f.utc_time_ns - (((f.utc_time_ns % kNsPerCs) + kNsPerCs) % kNsPerCs);
  return utc_fields_from_unix_ns(t);
}

std::string time_field(const GnssFix& f) {
  if (!f.time_valid) return "";
  const UtcFields u = wire_time(f);
  return format("%02d%02d%02d.%02d", u.hour, u.minute, u.second,
                static_cast<int>(u.nanosecond / kNsPerCs));
}

//! "ddmm.mmmmmmm,N" (deg_digits = 2) or "dddmm.mmmmmmm,E" (3), rounded in integers
//! so that 59.99999995 minutes carries into the degrees.
std::string angle_fields(double deg, int deg_digits, char pos, char neg) {
  constexpr std::int64_t kUnitsPerMin = 10'000'000;
  const std::int64_t total = std::llround(std::fabs(deg) * 60.0 * kUnitsPerMin);
  const std::int64_t whole_deg = total / (60 * kUnitsPerMin);
  const std::int64_t rem = total % (60 * kUnitsPerMin);
  return format("%0*lld%02lld.%07lld,%c", deg_digits, static_cast<long long>(whole_deg),
                static_cast<long long>(rem / kUnitsPerMin),
                static_cast<long long>(rem % kUnitsPerMin), deg < 0.0 ? neg : pos);
}

std::string position_fields(const GnssFix& f) {
  if (!has_position(f)) return ",,,";
  return angle_fields(f.latitude_deg, 2, 'N', 'S') + "," +
         angle_fields(f.longitude_deg, 3, 'E', 'W');
}

char mode_indicator(const GnssFix& f) {
  if (!has_position(f)) return 'N';
  if (f.fix_type == FixType::kDeadReckoning) return 'E';
  return f.differential ? 'D' : 'A';
}

int gsa_dimension(const GnssFix& f) {
  switch (f.fix_type) {
    case FixType::kFix3D:
    case FixType::kGnssDeadReckoning:
      return 3;
    case FixType::kFix2D:
    case FixType::kDeadReckoning:
      return 2;
    default:
      return 1;
  }
}

std::optional<double> to_double(const std::string& s) {
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

std::optional<int> to_int(const std::string& s) {
  if (s.empty()) return std::nullopt;
  int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

//! "hhmmss.ss" to ns since midnight.
std::optional<TimeOfDayNs> parse_time(const std::string& s) {
  if (s.size() < 6) return std::nullopt;
  const auto hh = to_int(s.substr(0, 2));
  const auto mm = to_int(s.substr(2, 2));
  const auto ss = to_double(s.substr(4));
  if (!hh || !mm || !ss || *hh > 23 || *mm > 59 || *ss < 0.0 || *ss >= 61.0) return std::nullopt;
  return (std::int64_t{*hh} * 3600 + *mm * 60) * kNsPerS + std::llround(*ss * 1e9);
}

//! "ddmm.mmmm" + hemisphere to degrees.
std::optional<double> parse_angle(const std::string& v, const std::string& hemi, int deg_digits,
                                  char pos, char neg, double limit) {
  if (v.size() < static_cast<std::size_t>(deg_digits) + 2 || hemi.size() != 1) return std::nullopt;
  const auto d = to_int(v.substr(0, deg_digits));
  const auto m = to_double(v.substr(deg_digits));
  if (!d || !m || *m < 0.0 || *m >= 60.0) return std::nullopt;
  const double deg = *d + *m / 60.0;
  if (deg > limit) return std::nullopt;
  if (hemi[0] == pos) return deg;
  if (hemi[0] == neg) return -deg;
  return std::nullopt;
}

std::string opt_field(double v, const char* fmt) {
  return format(fmt, v);
}

}  // namespace

std::uint8_t nmea_checksum(std::string_view body) {
  std::uint8_t c = 0;
  for (const char ch : body) c ^= static_cast<std::uint8_t>(ch);
  return c;
}

std::string nmea_frame(std::string_view body) {
  std::string out;
  out.reserve(body.size() + 6);
  out.push_back('$');
  out.append(body);
  out.append(format("*%02X\r\n", nmea_checksum(body)));
  return out;
}

std::string encode_gga(const GnssFix& f, std::string_view talker) {
  const bool pos = has_position(f);
  const int quality =
      !pos ? 0 : (f.fix_type == FixType::kDeadReckoning ? 6 : (f.differential ? 2 : 1));
  std::string body = std::string(talker) + "GGA," + time_field(f) + "," + position_fields(f) + "," +
                     format("%d,%02d,", quality, f.satellites_used) +
                     (pos ? opt_field(f.hdop, "%.2f") : "") + ",";
  if (pos) {
    body += format("%.3f,M,%.3f,M,,", f.altitude_msl_m, f.geoid_separation_m);
  } else {
    body += ",M,,M,,";
  }
  return nmea_frame(body);
}

std::string encode_rmc(const GnssFix& f, std::string_view talker) {
  const bool pos = has_position(f);
  std::string body = std::string(talker) + "RMC," + time_field(f) + "," + (pos ? "A" : "V") + "," +
                     position_fields(f) + ",";
  if (pos) {
    body += format("%.3f,%.2f", f.ground_speed_m_s() / kKnotToMS, f.course_deg());
  } else {
    body += ",";
  }
  body += ",";
  if (f.time_valid) {
    const UtcFields u = wire_time(f);
    body += format("%02d%02d%02d", u.day, u.month, u.year % 100);
  }
  body += std::string(",,,") + mode_indicator(f);
  return nmea_frame(body);
}

std::string encode_gsa(const GnssFix& f, std::string_view talker) {
  std::string body = std::string(talker) + format("GSA,A,%d", gsa_dimension(f));
  for (std::size_t i = 0; i < 12; ++i) {
    body += ",";
    if (i < f.used_prns.size()) body += format("%02u", static_cast<unsigned>(f.used_prns[i]));
  }
  if (has_position(f)) {
    body += format(",%.2f,%.2f,%.2f", f.pdop, f.hdop, f.vdop);
  } else {
    body += ",,,";
  }
  return nmea_frame(body);
}

std::string encode_vtg(const GnssFix& f, std::string_view talker) {
  std::string body = std::string(talker) + "VTG,";
  if (has_position(f)) {
    const double v = f.ground_speed_m_s();
    body += format("%.2f,T,,M,%.3f,N,%.3f,K,", f.course_deg(), v / kKnotToMS, v * 3.6);
  } else {
    body += ",T,,M,,N,,K,";
  }
  body += mode_indicator(f);
  return nmea_frame(body);
}

std::vector<std::string> encode_gsv(const GnssFix& f, std::string_view talker) {
  const std::size_t n = f.in_view.size();
  const std::size_t count = n == 0 ? 1 : (n + 3) / 4;
  std::vector<std::string> out;
  for (std::size_t m = 0; m < count; ++m) {
    std::string body = std::string(talker) + format("GSV,%zu,%zu,%02zu", count, m + 1, n);
    for (std::size_t i = m * 4; i < std::min(n, m * 4 + 4); ++i) {
      const SatelliteInView& s = f.in_view[i];
      body += format(",%02u,%02d,%03u,", static_cast<unsigned>(s.prn), s.elevation_deg,
                     static_cast<unsigned>(s.azimuth_deg));
      if (s.snr_dbhz >= 0) body += format("%02d", s.snr_dbhz);
    }
    out.push_back(nmea_frame(body));
  }
  return out;
}

NmeaReadStatus NmeaSentenceReader::push(std::uint8_t byte, NmeaSentence& out) {
  if (byte == '$') {  // a new start always resynchronises, even mid-sentence
    const bool dropped = active_;
    active_ = true;
    line_.clear();
    return dropped ? NmeaReadStatus::kMalformed : NmeaReadStatus::kNeedMore;
  }
  if (!active_) return NmeaReadStatus::kNeedMore;
  if (byte == '\r') return NmeaReadStatus::kNeedMore;
  if (byte == '\n') {
    active_ = false;
    return finish(out);
  }
  if (byte < 0x20 || byte > 0x7e || line_.size() >= kNmeaMaxSentenceLength) {
    reset();
    return NmeaReadStatus::kMalformed;
  }
  line_.push_back(static_cast<char>(byte));
  return NmeaReadStatus::kNeedMore;
}

NmeaReadStatus NmeaSentenceReader::finish(NmeaSentence& out) {
  const auto star = line_.rfind('*');
  if (star == std::string::npos || star + 3 != line_.size() || star < 5) {
    return NmeaReadStatus::kMalformed;
  }
  unsigned sent = 0;
  const auto r = std::from_chars(line_.data() + star + 1, line_.data() + line_.size(), sent, 16);
  if (r.ec != std::errc{} || r.ptr != line_.data() + line_.size())
    return NmeaReadStatus::kMalformed;
  const std::string_view body(line_.data(), star);
  if (nmea_checksum(body) != sent) return NmeaReadStatus::kBadChecksum;
  out.fields.clear();
  std::size_t start = 0;
  std::string address;
  bool first = true;
  while (true) {
    const auto comma = body.find(',', start);
    const auto piece =
        body.substr(start, comma == std::string_view::npos ? body.size() - start : comma - start);
    if (first) {
      address = std::string(piece);
      first = false;
    } else {
      out.fields.emplace_back(piece);
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (address.size() != 5) return NmeaReadStatus::kMalformed;
  out.talker = address.substr(0, 2);
  out.type = address.substr(2);
  return NmeaReadStatus::kSentence;
}

std::optional<NmeaGga> parse_gga(const NmeaSentence& s) {
  if (s.type != "GGA" || s.fields.size() < 14) return std::nullopt;
  const auto& f = s.fields;
  NmeaGga g;
  if (!f[0].empty()) {
    g.time_of_day_ns = parse_time(f[0]);
    if (!g.time_of_day_ns) return std::nullopt;
  }
  const auto q = to_int(f[5]);
  if (!q) return std::nullopt;
  g.quality = *q;
  if (!f[1].empty() || !f[3].empty()) {
    const auto lat = parse_angle(f[1], f[2], 2, 'N', 'S', 90.0);
    const auto lon = parse_angle(f[3], f[4], 3, 'E', 'W', 180.0);
    if (!lat || !lon) return std::nullopt;
    g.has_position = true;
    g.latitude_deg = *lat;
    g.longitude_deg = *lon;
  }
  g.satellites_used = to_int(f[6]).value_or(0);
  g.hdop = to_double(f[7]);
  g.altitude_msl_m = to_double(f[8]);
  g.geoid_separation_m = to_double(f[10]);
  return g;
}

std::optional<NmeaRmc> parse_rmc(const NmeaSentence& s) {
  if (s.type != "RMC" || s.fields.size() < 11) return std::nullopt;
  const auto& f = s.fields;
  NmeaRmc r;
  if (!f[0].empty()) {
    r.time_of_day_ns = parse_time(f[0]);
    if (!r.time_of_day_ns) return std::nullopt;
  }
  if (f[1] != "A" && f[1] != "V") return std::nullopt;
  r.valid = f[1] == "A";
  if (!f[2].empty() || !f[4].empty()) {
    const auto lat = parse_angle(f[2], f[3], 2, 'N', 'S', 90.0);
    const auto lon = parse_angle(f[4], f[5], 3, 'E', 'W', 180.0);
    if (!lat || !lon) return std::nullopt;
    r.has_position = true;
    r.latitude_deg = *lat;
    r.longitude_deg = *lon;
  }
  if (const auto kn = to_double(f[6])) r.speed_m_s = *kn * kKnotToMS;
  r.course_deg = to_double(f[7]);
  if (!f[8].empty()) {
    const auto dd = f[8].size() == 6 ? to_int(f[8].substr(0, 2)) : std::nullopt;
    const auto mo = f[8].size() == 6 ? to_int(f[8].substr(2, 2)) : std::nullopt;
    const auto yy = f[8].size() == 6 ? to_int(f[8].substr(4, 2)) : std::nullopt;
    if (!dd || !mo || !yy || *dd < 1 || *dd > 31 || *mo < 1 || *mo > 12) return std::nullopt;
    UtcFields d;
    d.year = 2000 + *yy;  // receivers of this era report 20yy
    d.month = *mo;
    d.day = *dd;
    r.date = d;
  }
  if (s.fields.size() >= 12 && s.fields[11].size() == 1) r.mode = s.fields[11][0];
  return r;
}

std::optional<NmeaGsa> parse_gsa(const NmeaSentence& s) {
  if (s.type != "GSA" || s.fields.size() < 17) return std::nullopt;
  const auto& f = s.fields;
  NmeaGsa g;
  const auto dim = to_int(f[1]);
  if (!dim || *dim < 1 || *dim > 3) return std::nullopt;
  g.fix_dimension = *dim;
  for (std::size_t i = 2; i < 14; ++i) {
    if (const auto prn = to_int(f[i]); prn && *prn > 0 && *prn < 1000) {
      g.prns.push_back(static_cast<std::uint16_t>(*prn));
    }
  }
  g.pdop = to_double(f[14]);
  g.hdop = to_double(f[15]);
  g.vdop = to_double(f[16]);
  return g;
}

std::optional<NmeaVtg> parse_vtg(const NmeaSentence& s) {
  if (s.type != "VTG" || s.fields.size() < 8) return std::nullopt;
  NmeaVtg v;
  v.course_deg = to_double(s.fields[0]);
  if (const auto kn = to_double(s.fields[4])) v.speed_m_s = *kn * kKnotToMS;
  if (s.fields.size() >= 9 && s.fields[8].size() == 1) v.mode = s.fields[8][0];
  return v;
}

std::optional<NmeaGsv> parse_gsv(const NmeaSentence& s) {
  if (s.type != "GSV" || s.fields.size() < 3) return std::nullopt;
  const auto& f = s.fields;
  const auto count = to_int(f[0]);
  const auto index = to_int(f[1]);
  const auto view = to_int(f[2]);
  if (!count || !index || !view || *index < 1 || *index > *count || *view < 0) return std::nullopt;
  NmeaGsv g;
  g.message_count = *count;
  g.message_index = *index;
  g.satellites_in_view = *view;
  for (std::size_t i = 3; i + 2 < f.size(); i += 4) {  // PRN, elevation, azimuth[, SNR]
    const auto prn = to_int(f[i]);
    if (!prn) return std::nullopt;
    SatelliteInView sat;
    sat.prn = static_cast<std::uint16_t>(*prn);
    sat.elevation_deg = static_cast<std::int16_t>(to_int(f[i + 1]).value_or(0));
    sat.azimuth_deg = static_cast<std::uint16_t>(to_int(f[i + 2]).value_or(0));
    sat.snr_dbhz = static_cast<std::int16_t>(i + 3 < f.size() ? to_int(f[i + 3]).value_or(-1) : -1);
    g.satellites.push_back(sat);
  }
  return g;
}

}  // namespace firmware_bridge::gnss
