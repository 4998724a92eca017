#include "firmware_bridge/gnss/stream_decoder.hpp"

#include <cmath>
#include <numbers>

namespace firmware_bridge::gnss {

namespace {
constexpr std::int64_t kNsPerDay = 86'400LL * 1'000'000'000LL;
constexpr double kDegToRad = std::numbers::pi / 180.0;
}  // namespace

std::size_t GnssStreamDecoder::feed(std::span<const std::uint8_t> bytes,
                                    std::vector<GnssFix>& out) {
  const std::size_t before = out.size();
  for (const std::uint8_t b : bytes) push_byte(b, out);
  return out.size() - before;
}

void GnssStreamDecoder::push_byte(std::uint8_t byte, std::vector<GnssFix>& out) {
  ++counters_.bytes;
  // A lone 0xB5 not followed by 0x62 gives the byte back to the NMEA side.
  if (ubx_sync1_seen_) {
    ubx_sync1_seen_ = false;
    if (byte == kUbxSync2) {
      ubx_.push(byte, frame_);
      return;
    }
    ubx_.reset();
    ++counters_.stray_bytes;
  }
  if (ubx_.in_frame()) {
    switch (ubx_.push(byte, frame_)) {
      case UbxReadStatus::kFrame:
        ++counters_.ubx_frames;
        on_ubx(frame_, out);
        break;
      case UbxReadStatus::kBadChecksum:
        ++counters_.ubx_bad_checksum;
        break;
      case UbxReadStatus::kBadLength:
        ++counters_.ubx_bad_length;
        break;
      case UbxReadStatus::kNeedMore:
        break;
    }
    return;
  }
  if (byte == kUbxSync1) {
    if (nmea_.in_sentence()) {
      nmea_.reset();
      ++counters_.nmea_malformed;
    }
    ubx_.push(byte, frame_);
    ubx_sync1_seen_ = true;
    return;
  }
  if (!nmea_.in_sentence() && byte != '$') {
    if (byte != '\r' && byte != '\n') ++counters_.stray_bytes;
    return;
  }
  switch (nmea_.push(byte, sentence_)) {
    case NmeaReadStatus::kSentence:
      ++counters_.nmea_sentences;
      on_sentence(sentence_, out);
      break;
    case NmeaReadStatus::kBadChecksum:
      ++counters_.nmea_bad_checksum;
      break;
    case NmeaReadStatus::kMalformed:
      ++counters_.nmea_malformed;
      break;
    case NmeaReadStatus::kNeedMore:
      break;
  }
}

void GnssStreamDecoder::on_sentence(const NmeaSentence& s, std::vector<GnssFix>& out) {
  if (s.type == "GGA") {
    auto g = parse_gga(s);
    if (!g) {
      ++counters_.nmea_malformed;
      return;
    }
    if (epoch_.gga) begin_epoch(std::nullopt, out);
    begin_epoch(g->time_of_day_ns, out);
    epoch_.gga = std::move(g);
  } else if (s.type == "RMC") {
    auto r = parse_rmc(s);
    if (!r) {
      ++counters_.nmea_malformed;
      return;
    }
    if (epoch_.rmc) begin_epoch(std::nullopt, out);
    begin_epoch(r->time_of_day_ns, out);
    epoch_.rmc = std::move(r);
  } else if (s.type == "GSA") {
    auto g = parse_gsa(s);
    if (!g) {
      ++counters_.nmea_malformed;
      return;
    }
    epoch_.started = true;
    epoch_.gsa = std::move(g);
  } else if (s.type == "VTG") {
    auto v = parse_vtg(s);
    if (!v) {
      ++counters_.nmea_malformed;
      return;
    }
    epoch_.started = true;
    epoch_.vtg = std::move(v);
  } else if (s.type == "GSV") {
    auto g = parse_gsv(s);
    if (!g) {
      ++counters_.nmea_malformed;
      return;
    }
    if (g->message_index == 1) epoch_.in_view.clear();
    epoch_.in_view.insert(epoch_.in_view.end(), g->satellites.begin(), g->satellites.end());
    epoch_.started = true;
  } else {
    ++counters_.nmea_ignored;
    return;
  }
  maybe_complete(out);
}

void GnssStreamDecoder::begin_epoch(std::optional<TimeOfDayNs> tod, std::vector<GnssFix>& out) {
  const bool forced = !tod.has_value();
  const bool differs = tod && epoch_.time_of_day_ns && *tod != *epoch_.time_of_day_ns;
  if (epoch_.started && (forced || differs)) {
    if (epoch_.gga) emit(out);
    epoch_ = Epoch{};
  }
  epoch_.started = true;
  if (tod) epoch_.time_of_day_ns = tod;
}

void GnssStreamDecoder::maybe_complete(std::vector<GnssFix>& out) {
  if (epoch_.gga && epoch_.rmc && epoch_.gsa) {
    emit(out);
    epoch_ = Epoch{};
  }
}

std::size_t GnssStreamDecoder::flush(std::vector<GnssFix>& out) {
  if (!epoch_.gga) return 0;
  emit(out);
  epoch_ = Epoch{};
  return 1;
}

void GnssStreamDecoder::emit(std::vector<GnssFix>& out) {
  const NmeaGga& g = *epoch_.gga;
  GnssFix f;
  f.source = FixSource::kNmea;
  if (g.quality > 0 && g.has_position) {
    f.fix_type = g.quality == 6 ? FixType::kDeadReckoning
                                : (g.altitude_msl_m ? FixType::kFix3D : FixType::kFix2D);
  }
  if (epoch_.gsa && f.fix_type != FixType::kNoFix && f.fix_type != FixType::kDeadReckoning) {
    f.fix_type = epoch_.gsa->fix_dimension == 3   ? FixType::kFix3D
                 : epoch_.gsa->fix_dimension == 2 ? FixType::kFix2D
                                                  : FixType::kNoFix;
  }
  f.differential = g.quality == 2;
  f.latitude_deg = g.latitude_deg;
  f.longitude_deg = g.longitude_deg;
  f.altitude_msl_m = g.altitude_msl_m.value_or(0.0);
  f.geoid_separation_m = g.geoid_separation_m.value_or(0.0);
  f.satellites_used = g.satellites_used;
  f.hdop = g.hdop.value_or(99.99);
  if (epoch_.gsa) {
    f.pdop = epoch_.gsa->pdop.value_or(99.99);
    f.hdop = epoch_.gsa->hdop.value_or(f.hdop);
    f.vdop = epoch_.gsa->vdop.value_or(99.99);
    f.used_prns = epoch_.gsa->prns;
  }
  std::optional<double> speed;
  std::optional<double> course;
  if (epoch_.rmc) {
    speed = epoch_.rmc->speed_m_s;
    course = epoch_.rmc->course_deg;
    if (epoch_.rmc->date && epoch_.time_of_day_ns) {
      const std::int64_t midnight = unix_ns_from_utc_fields(*epoch_.rmc->date);
      f.utc_time_ns = midnight + (*epoch_.time_of_day_ns % kNsPerDay);
      f.time_valid = true;
    }
  }
  if (epoch_.vtg) {
    if (!speed) speed = epoch_.vtg->speed_m_s;
    if (!course) course = epoch_.vtg->course_deg;
  }
  if (speed && course) {
    f.vel_north_m_s = *speed * std::cos(*course * kDegToRad);
    f.vel_east_m_s = *speed * std::sin(*course * kDegToRad);
  }
  f.in_view = epoch_.in_view;
  ++counters_.fixes;
  out.push_back(std::move(f));
}

void GnssStreamDecoder::on_ubx(const UbxFrame& frame, std::vector<GnssFix>& out) {
  if (frame.cls != kUbxClassNav || frame.id != kUbxIdNavPvt) {
    ++counters_.ubx_ignored;
    return;
  }
  const auto pvt = decode_nav_pvt(frame.payload);
  if (!pvt) {
    ++counters_.ubx_bad_length;
    return;
  }
  ++counters_.fixes;
  out.push_back(fix_from_nav_pvt(*pvt));
}

}  // namespace firmware_bridge::gnss
