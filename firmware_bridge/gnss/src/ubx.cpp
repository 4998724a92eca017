#include "firmware_bridge/gnss/ubx.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "firmware_bridge/bytes/little_endian.hpp"

namespace firmware_bridge::gnss {

namespace {

//! Little-endian writer/reader over a fixed buffer.
template <typename T>
void put(std::uint8_t* buf, std::size_t off, T v) {
  bytes::store_le(buf + off, v);
}

template <typename T>
T get(std::span<const std::uint8_t> buf, std::size_t off) {
  return bytes::load_le<T>(buf.data() + off);
}

std::int32_t clamp_i32(double v) {
  if (!std::isfinite(v)) return 0;
  if (v > 2147483647.0) return 2147483647;
  if (v < -2147483648.0) return -2147483647 - 1;
  return static_cast<std::int32_t>(std::llround(v));
}

std::uint32_t clamp_u32(double v) {
  if (!std::isfinite(v) || v < 0.0) return 0;
  if (v > 4294967295.0) return 4294967295u;
  return static_cast<std::uint32_t>(std::llround(v));
}

}  // namespace

std::array<std::uint8_t, 2> ubx_checksum(std::span<const std::uint8_t> bytes) {
  std::uint8_t a = 0;
  std::uint8_t b = 0;
  for (const std::uint8_t x : bytes) {
    a = static_cast<std::uint8_t>(a + x);
    b = static_cast<std::uint8_t>(b + a);
  }
  return {a, b};
}

std::vector<std::uint8_t> ubx_frame(std::uint8_t cls, std::uint8_t id,
                                    std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> f;
  f.reserve(payload.size() + 8);
  f.push_back(kUbxSync1);
  f.push_back(kUbxSync2);
  f.push_back(cls);
  f.push_back(id);
  f.push_back(static_cast<std::uint8_t>(payload.size() & 0xff));
  f.push_back(static_cast<std::uint8_t>(payload.size() >> 8));
  f.insert(f.end(), payload.begin(), payload.end());
  const auto ck = ubx_checksum(std::span<const std::uint8_t>(f).subspan(2));
  f.push_back(ck[0]);
  f.push_back(ck[1]);
  return f;
}

std::array<std::uint8_t, kUbxNavPvtLength> encode_nav_pvt_payload(const NavPvt& p) {
  std::array<std::uint8_t, kUbxNavPvtLength> b{};
  std::uint8_t* d = b.data();
  put(d, 0, p.itow_ms);
  put(d, 4, p.year);
  put(d, 6, p.month);
  put(d, 7, p.day);
  put(d, 8, p.hour);
  put(d, 9, p.minute);
  put(d, 10, p.second);
  put(d, 11, p.valid);
  put(d, 12, p.t_acc_ns);
  put(d, 16, p.nano_ns);
  put(d, 20, p.fix_type);
  put(d, 21, p.flags);
  put(d, 22, p.flags2);
  put(d, 23, p.num_sv);
  put(d, 24, p.lon_1e7_deg);
  put(d, 28, p.lat_1e7_deg);
  put(d, 32, p.height_mm);
  put(d, 36, p.h_msl_mm);
  put(d, 40, p.h_acc_mm);
  put(d, 44, p.v_acc_mm);
  put(d, 48, p.vel_n_mm_s);
  put(d, 52, p.vel_e_mm_s);
  put(d, 56, p.vel_d_mm_s);
  put(d, 60, p.g_speed_mm_s);
  put(d, 64, p.head_mot_1e5_deg);
  put(d, 68, p.s_acc_mm_s);
  put(d, 72, p.head_acc_1e5_deg);
  put(d, 76, p.p_dop_0_01);
  put(d, 78, p.flags3);
  put(d, 84, p.head_veh_1e5_deg);
  put(d, 88, p.mag_dec_1e2_deg);
  put(d, 90, p.mag_acc_1e2_deg);
  return b;
}

std::vector<std::uint8_t> encode_nav_pvt(const NavPvt& p) {
  const auto payload = encode_nav_pvt_payload(p);
  return ubx_frame(kUbxClassNav, kUbxIdNavPvt, payload);
}

std::optional<NavPvt> decode_nav_pvt(std::span<const std::uint8_t> b) {
  if (b.size() != kUbxNavPvtLength) return std::nullopt;
  NavPvt p;
  p.itow_ms = get<std::uint32_t>(b, 0);
  p.year = get<std::uint16_t>(b, 4);
  p.month = b[6];
  p.day = b[7];
  p.hour = b[8];
  p.minute = b[9];
  p.second = b[10];
  p.valid = b[11];
  p.t_acc_ns = get<std::uint32_t>(b, 12);
  p.nano_ns = get<std::int32_t>(b, 16);
  p.fix_type = b[20];
  p.flags = b[21];
  p.flags2 = b[22];
  p.num_sv = b[23];
  p.lon_1e7_deg = get<std::int32_t>(b, 24);
  p.lat_1e7_deg = get<std::int32_t>(b, 28);
  p.height_mm = get<std::int32_t>(b, 32);
  p.h_msl_mm = get<std::int32_t>(b, 36);
  p.h_acc_mm = get<std::uint32_t>(b, 40);
  p.v_acc_mm = get<std::uint32_t>(b, 44);
  p.vel_n_mm_s = get<std::int32_t>(b, 48);
  p.vel_e_mm_s = get<std::int32_t>(b, 52);
  p.vel_d_mm_s = get<std::int32_t>(b, 56);
  p.g_speed_mm_s = get<std::int32_t>(b, 60);
  p.head_mot_1e5_deg = get<std::int32_t>(b, 64);
  p.s_acc_mm_s = get<std::uint32_t>(b, 68);
  p.head_acc_1e5_deg = get<std::uint32_t>(b, 72);
  p.p_dop_0_01 = get<std::uint16_t>(b, 76);
  p.flags3 = b[78];
  p.head_veh_1e5_deg = get<std::int32_t>(b, 84);
  p.mag_dec_1e2_deg = get<std::int16_t>(b, 88);
  p.mag_acc_1e2_deg = get<std::uint16_t>(b, 90);
  return p;
}

NavPvt nav_pvt_from_fix(const GnssFix& f, int leap_seconds) {
  NavPvt p;
  const bool pos = f.fix_type != FixType::kNoFix && f.fix_type != FixType::kTimeOnly;
  if (f.time_valid) {
    const UtcFields u = utc_fields_from_unix_ns(f.utc_time_ns);
    p.itow_ms = gps_time_of_week_ms(f.utc_time_ns, leap_seconds);
    p.year = static_cast<std::uint16_t>(u.year);
    p.month = static_cast<std::uint8_t>(u.month);
    p.day = static_cast<std::uint8_t>(u.day);
    p.hour = static_cast<std::uint8_t>(u.hour);
    p.minute = static_cast<std::uint8_t>(u.minute);
    p.second = static_cast<std::uint8_t>(u.second);
    p.nano_ns = static_cast<std::int32_t>(u.nanosecond);
    p.valid = 0x07;   // date, time, fully resolved
    p.flags2 = 0xC0;  // date and time confirmed
    p.t_acc_ns = 30;
  }
  p.fix_type = static_cast<std::uint8_t>(f.fix_type);
  p.flags = static_cast<std::uint8_t>((pos ? 0x01 : 0x00) | (f.differential ? 0x02 : 0x00));
  p.num_sv = static_cast<std::uint8_t>(std::clamp(f.satellites_used, 0, 255));
  p.lon_1e7_deg = clamp_i32(f.longitude_deg * 1e7);
  p.lat_1e7_deg = clamp_i32(f.latitude_deg * 1e7);
  p.h_msl_mm = clamp_i32(f.altitude_msl_m * 1e3);
  p.height_mm = clamp_i32((f.altitude_msl_m + f.geoid_separation_m) * 1e3);
  p.h_acc_mm = clamp_u32(f.horizontal_accuracy_m * 1e3);
  p.v_acc_mm = clamp_u32(f.vertical_accuracy_m * 1e3);
  p.vel_n_mm_s = clamp_i32(f.vel_north_m_s * 1e3);
  p.vel_e_mm_s = clamp_i32(f.vel_east_m_s * 1e3);
  p.vel_d_mm_s = clamp_i32(f.vel_down_m_s * 1e3);
  p.g_speed_mm_s = clamp_i32(f.ground_speed_m_s() * 1e3);
  p.head_mot_1e5_deg = clamp_i32(f.course_deg() * 1e5);
  p.s_acc_mm_s = clamp_u32(f.speed_accuracy_m_s * 1e3);
  p.head_acc_1e5_deg = 180 * 100000;
  p.p_dop_0_01 = static_cast<std::uint16_t>(std::clamp(std::lround(f.pdop * 100.0), 0L, 65535L));
  p.flags3 = pos ? 0x00 : 0x01;
  return p;
}

GnssFix fix_from_nav_pvt(const NavPvt& p) {
  GnssFix f;
  f.source = FixSource::kUbx;
  f.fix_type = p.fix_type <= 5 ? static_cast<FixType>(p.fix_type) : FixType::kNoFix;
  if ((p.flags & 0x01) == 0 && f.fix_type != FixType::kTimeOnly) f.fix_type = FixType::kNoFix;
  f.differential = (p.flags & 0x02) != 0;
  f.latitude_deg = p.lat_1e7_deg * 1e-7;
  f.longitude_deg = p.lon_1e7_deg * 1e-7;
  f.altitude_msl_m = p.h_msl_mm * 1e-3;
  // In double: the difference of two fuzzed I4 heights overflows an int.
  f.geoid_separation_m = (static_cast<double>(p.height_mm) - p.h_msl_mm) * 1e-3;
  f.vel_north_m_s = p.vel_n_mm_s * 1e-3;
  f.vel_east_m_s = p.vel_e_mm_s * 1e-3;
  f.vel_down_m_s = p.vel_d_mm_s * 1e-3;
  f.satellites_used = p.num_sv;
  f.pdop = p.p_dop_0_01 * 0.01;
  f.horizontal_accuracy_m = p.h_acc_mm * 1e-3;
  f.vertical_accuracy_m = p.v_acc_mm * 1e-3;
  f.speed_accuracy_m_s = p.s_acc_mm_s * 1e-3;
  // Years outside GPS's era would overflow the nanosecond clock; a receiver
  // never reports them, a corrupt frame might.
  f.time_valid = (p.valid & 0x03) == 0x03 && p.year >= 1980 && p.year <= 2200 && p.month >= 1 &&
                 p.month <= 12 && p.day >= 1 && p.day <= 31 && p.hour < 24 && p.minute < 60 &&
                 p.second <= 60;
  if (f.time_valid) {
    UtcFields u;
    u.year = p.year;
    u.month = p.month;
    u.day = p.day;
    u.hour = p.hour;
    u.minute = p.minute;
    u.second = p.second;
    u.nanosecond = 0;
    f.utc_time_ns = unix_ns_from_utc_fields(u) + p.nano_ns;
  }
  return f;
}

UbxReadStatus UbxFrameReader::push(std::uint8_t byte, UbxFrame& out) {
  switch (state_) {
    case State::kSync1:
      if (byte == kUbxSync1) state_ = State::kSync2;
      return UbxReadStatus::kNeedMore;
    case State::kSync2:
      state_ =
          byte == kUbxSync2 ? State::kClass : (byte == kUbxSync1 ? State::kSync2 : State::kSync1);
      return UbxReadStatus::kNeedMore;
    case State::kClass:
      cls_ = byte;
      state_ = State::kId;
      return UbxReadStatus::kNeedMore;
    case State::kId:
      id_ = byte;
      state_ = State::kLen1;
      return UbxReadStatus::kNeedMore;
    case State::kLen1:
      length_ = byte;
      state_ = State::kLen2;
      return UbxReadStatus::kNeedMore;
    case State::kLen2:
      length_ = static_cast<std::uint16_t>(length_ | (byte << 8));
      if (length_ > kUbxMaxPayload) {
        state_ = State::kSync1;
        return UbxReadStatus::kBadLength;
      }
      payload_.clear();
      state_ = length_ == 0 ? State::kCkA : State::kPayload;
      return UbxReadStatus::kNeedMore;
    case State::kPayload:
      payload_.push_back(byte);
      if (payload_.size() == length_) state_ = State::kCkA;
      return UbxReadStatus::kNeedMore;
    case State::kCkA:
      ck_a_ = byte;
      state_ = State::kCkB;
      return UbxReadStatus::kNeedMore;
    case State::kCkB: {
      state_ = State::kSync1;
      std::uint8_t a = 0;
      std::uint8_t b = 0;
      auto add = [&](std::uint8_t x) {
        a = static_cast<std::uint8_t>(a + x);
        b = static_cast<std::uint8_t>(b + a);
      };
      add(cls_);
      add(id_);
      add(static_cast<std::uint8_t>(length_ & 0xff));
      add(static_cast<std::uint8_t>(length_ >> 8));
      for (const std::uint8_t x : payload_) add(x);
      if (a != ck_a_ || b != byte) return UbxReadStatus::kBadChecksum;
      out.cls = cls_;
      out.id = id_;
      out.payload = payload_;
      return UbxReadStatus::kFrame;
    }
  }
  return UbxReadStatus::kNeedMore;
}

}  // namespace firmware_bridge::gnss
