#include "firmware_bridge/telemetry/gnss_correction.hpp"

#include <nlohmann/json.hpp>

#include "json_fields.hpp"

namespace firmware_bridge::telemetry {

namespace {

using namespace detail;

CorrectionStatus status_of(const json& j) {
  const std::string s = text(j, "status");
  if (s == "surveying") return CorrectionStatus::surveying;
  if (s == "correcting") return CorrectionStatus::correcting;
  if (s == "no_fix") return CorrectionStatus::no_fix;
  throw FieldError{"status: expected surveying, correcting or no_fix"};
}

double latitude(const json& o, const char* where) {
  const double v = number(o, "latitude_deg");
  if (v < -90 || v > 90) throw FieldError{std::string(where) + ".latitude_deg: expected -90..90"};
  return v;
}

double longitude(const json& o, const char* where) {
  const double v = number(o, "longitude_deg");
  if (v < -180 || v > 180)
    throw FieldError{std::string(where) + ".longitude_deg: expected -180..180"};
  return v;
}

GnssCorrectionMessage parse(const json& j) {
  if (!j.is_object()) throw FieldError{"datagram: expected a JSON object"};
  if (text(j, "type") != "gnss_correction") throw FieldError{"type: expected \"gnss_correction\""};
  if (number(j, "version") != kGnssCorrectionVersion) throw FieldError{"version: expected 1"};
  GnssCorrectionMessage m;
  m.station = text(j, "station");
  m.seq = count(j, "seq");
  m.t_utc_s = number(j, "t_utc_s");
  m.status = status_of(j);
  const json& f = object(j, "field");
  m.field = {latitude(f, "field"), longitude(f, "field"), number(f, "height_m"),
             number(f, "x_bearing_deg")};
  const json& s = object(j, "surveyed");
  m.surveyed = {latitude(s, "surveyed"), longitude(s, "surveyed"), number(s, "height_m")};
  if (j.contains("offset_ned_m")) m.offset_ned_m = numbers<3>(j, "offset_ned_m");
  if (m.status == CorrectionStatus::correcting && !m.offset_ned_m)
    throw FieldError{"offset_ned_m: missing (status correcting)"};
  const std::uint64_t fixes = count(j, "fixes");
  if (fixes > 0xFFFFFFFFu) throw FieldError{"fixes: expected at most 4294967295"};
  m.fixes = static_cast<std::uint32_t>(fixes);
  m.window_s = number(j, "window_s");
  if (m.window_s < 0) throw FieldError{"window_s: expected a non-negative number"};
  return m;
}

}  // namespace

std::string_view to_string(CorrectionStatus status) {
  switch (status) {
    case CorrectionStatus::surveying:
      return "surveying";
    case CorrectionStatus::correcting:
      return "correcting";
    case CorrectionStatus::no_fix:
      return "no_fix";
  }
  return "no_fix";
}

std::string encode(const GnssCorrectionMessage& m) {
  json j = {{"type", "gnss_correction"},
            {"version", kGnssCorrectionVersion},
            {"station", m.station},
            {"seq", m.seq},
            {"t_utc_s", m.t_utc_s},
            {"status", to_string(m.status)},
            {"field",
             {{"latitude_deg", m.field.latitude_deg},
              {"longitude_deg", m.field.longitude_deg},
              {"height_m", m.field.height_m},
              {"x_bearing_deg", m.field.x_bearing_deg}}},
            {"surveyed",
             {{"latitude_deg", m.surveyed.latitude_deg},
              {"longitude_deg", m.surveyed.longitude_deg},
              {"height_m", m.surveyed.height_m}}}};
  if (m.offset_ned_m) j["offset_ned_m"] = *m.offset_ned_m;
  j["fixes"] = m.fixes;
  j["window_s"] = m.window_s;
  return j.dump();
}

std::optional<GnssCorrectionMessage> decode_gnss_correction(std::span<const std::uint8_t> datagram,
                                                            std::string* error) {
  return detail::decode_json<GnssCorrectionMessage>(
      datagram, error, [](const nlohmann::json& j) { return parse(j); });
}

}  // namespace firmware_bridge::telemetry
