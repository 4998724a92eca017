#include "firmware_bridge/telemetry/downlink.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "json_fields.hpp"

namespace firmware_bridge::telemetry {

using nlohmann::json;

namespace {

using namespace detail;

std::vector<DownlinkDetection> parse_detections(const json& list) {
  if (!list.is_array()) throw FieldError{"detections: expected a list of objects"};
  if (list.size() > kMaxDownlinkDetections) {
    throw FieldError{"detections: more than " + std::to_string(kMaxDownlinkDetections)};
  }
  std::vector<DownlinkDetection> out;
  for (const auto& d : list) {
    if (!d.is_object()) throw FieldError{"detections: expected a list of objects"};
    const double camera = number(d, "camera");
    if (camera < 0 || camera > 255 || std::floor(camera) != camera) {
      throw FieldError{"detections.camera: expected an integer 0..255"};
    }
    const json& tracking = field(d, "tracking");
    if (!tracking.is_boolean()) throw FieldError{"detections.tracking: expected true or false"};
    out.push_back({static_cast<int>(camera), number(d, "t_fc_s"), numbers<2>(d, "p_world_m"),
                   number(d, "confidence"), tracking.get<bool>()});
  }
  return out;
}

DownlinkMessage parse(const json& j) {
  if (!j.is_object()) throw FieldError{"datagram: expected a JSON object"};
  if (text(j, "type") != "downlink") throw FieldError{"type: expected \"downlink\""};
  if (number(j, "version") != kDownlinkVersion) throw FieldError{"version: expected 1"};
  DownlinkMessage m;
  m.vehicle = text(j, "vehicle");
  m.seq = count(j, "seq");
  m.t_fc_s = number(j, "t_fc_s");
  m.mission_state = text(j, "mission_state");
  m.p_world_m = numbers<3>(j, "p_world_m");
  m.v_world_m_s = numbers<3>(j, "v_world_m_s");
  m.yaw_rad = number(j, "yaw_rad");
  const json& sp = field(j, "setpoint");
  if (!sp.is_object()) throw FieldError{"setpoint: expected an object"};
  m.setpoint = {number(sp, "roll_rad"), number(sp, "pitch_rad"), number(sp, "climb_m_s"),
                number(sp, "yaw_rate_rad_s")};
  if (j.contains("target")) {
    const json& t = j["target"];
    if (!t.is_object()) throw FieldError{"target: expected an object"};
    const json& visible = field(t, "visible");
    if (!visible.is_boolean()) throw FieldError{"target.visible: expected true or false"};
    m.target = DownlinkTarget{numbers<2>(t, "p_world_m"), numbers<2>(t, "v_world_m_s"),
                              visible.get<bool>()};
  }
  if (j.contains("detections")) m.detections = parse_detections(j["detections"]);
  if (j.contains("height_offset_m")) m.height_offset_m = number(j, "height_offset_m");
  if (j.contains("events")) {
    const json& e = j["events"];
    if (!e.is_array()) throw FieldError{"events: expected a list of strings"};
    for (const auto& item : e) {
      if (!item.is_string()) throw FieldError{"events: expected a list of strings"};
      m.events.push_back(item.get<std::string>());
    }
  }
  return m;
}

}  // namespace

std::string encode(const DownlinkMessage& m) {
  json j = {{"type", "downlink"},
            {"version", kDownlinkVersion},
            {"vehicle", m.vehicle},
            {"seq", m.seq},
            {"t_fc_s", m.t_fc_s},
            {"mission_state", m.mission_state},
            {"p_world_m", m.p_world_m},
            {"v_world_m_s", m.v_world_m_s},
            {"yaw_rad", m.yaw_rad},
            {"setpoint",
             {{"roll_rad", m.setpoint.roll_rad},
              {"pitch_rad", m.setpoint.pitch_rad},
              {"climb_m_s", m.setpoint.climb_m_s},
              {"yaw_rate_rad_s", m.setpoint.yaw_rate_rad_s}}}};
  if (m.target) {
    j["target"] = {{"p_world_m", m.target->p_world_m},
                   {"v_world_m_s", m.target->v_world_m_s},
                   {"visible", m.target->visible}};
  }
  if (!m.detections.empty()) {
    json list = json::array();
    const std::size_t first = m.detections.size() > kMaxDownlinkDetections
                                  ? m.detections.size() - kMaxDownlinkDetections
                                  : 0;
    for (std::size_t i = first; i < m.detections.size(); ++i) {
      const auto& d = m.detections[i];
      list.push_back({{"camera", d.camera},
                      {"t_fc_s", d.t_fc_s},
                      {"p_world_m", d.p_world_m},
                      {"confidence", d.confidence},
                      {"tracking", d.tracking}});
    }
    j["detections"] = std::move(list);
  }
  if (m.height_offset_m) j["height_offset_m"] = *m.height_offset_m;
  if (!m.events.empty()) j["events"] = m.events;
  return j.dump();
}

std::optional<DownlinkMessage> decode_downlink(std::span<const std::uint8_t> datagram,
                                               std::string* error) {
  return detail::decode_json<DownlinkMessage>(datagram, error,
                                              [](const nlohmann::json& j) { return parse(j); });
}

}  // namespace firmware_bridge::telemetry
