#include "firmware_bridge/gnss/fix.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

namespace firmware_bridge::gnss {

namespace {
constexpr std::int64_t kNsPerS = 1'000'000'000;
constexpr std::int64_t kSPerDay = 86'400;

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}
}  // namespace

UtcFields utc_fields_from_unix_ns(std::int64_t unix_ns) {
  using namespace std::chrono;
  const std::int64_t s = floor_div(unix_ns, kNsPerS);
  const std::int64_t day = floor_div(s, kSPerDay);
  const std::int64_t sod = s - day * kSPerDay;
  const year_month_day ymd{sys_days{days{day}}};
  UtcFields f;
  f.year = static_cast<int>(ymd.year());
  f.month = static_cast<int>(static_cast<unsigned>(ymd.month()));
  f.day = static_cast<int>(static_cast<unsigned>(ymd.day()));
  f.hour = static_cast<int>(sod / 3600);
  f.minute = static_cast<int>((sod % 3600) / 60);
  f.second = static_cast<int>(sod % 60);
  f.nanosecond = unix_ns - s * kNsPerS;
  return f;
}

std::int64_t unix_ns_from_utc_fields(const UtcFields& f) {
  using namespace std::chrono;
  const year_month_day ymd{year{f.year}, month{static_cast<unsigned>(f.month)},
                           day{static_cast<unsigned>(f.day)}};
  const std::int64_t days_since_epoch = sys_days{ymd}.time_since_epoch().count();
  const std::int64_t s = days_since_epoch * kSPerDay + f.hour * 3600 + f.minute * 60 + f.second;
  return s * kNsPerS + f.nanosecond;
}

std::uint32_t gps_time_of_week_ms(std::int64_t unix_ns, int leap_seconds) {
  // GPS epoch 1980-01-06 00:00:00 UTC is 315964800 s after the Unix epoch.
  constexpr std::int64_t kGpsEpochUnixS = 315'964'800;
  constexpr std::int64_t kWeekMs = 7 * kSPerDay * 1000;
  const std::int64_t gps_ms =
      floor_div(unix_ns, 1'000'000) - kGpsEpochUnixS * 1000 + std::int64_t{leap_seconds} * 1000;
  std::int64_t tow = gps_ms % kWeekMs;
  if (tow < 0) tow += kWeekMs;
  return static_cast<std::uint32_t>(tow);
}

double GnssFix::ground_speed_m_s() const {
  return std::hypot(vel_north_m_s, vel_east_m_s);
}

double GnssFix::course_deg() const {
  double c = std::atan2(vel_east_m_s, vel_north_m_s) * 180.0 / std::numbers::pi;
  if (c < 0.0) c += 360.0;
  return c;
}

}  // namespace firmware_bridge::gnss
