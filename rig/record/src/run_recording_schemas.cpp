#include "rig/record/run_recording_schemas.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rig::record::schemas {

namespace {

using J = nlohmann::ordered_json;

J number(const std::string& description) {
  return {{"type", "number"}, {"description", description}};
}
J integer(const std::string& description) {
  return {{"type", "integer"}, {"description", description}};
}
J boolean(const std::string& description) {
  return {{"type", "boolean"}, {"description", description}};
}
J text(const std::string& description) {
  return {{"type", "string"}, {"description", description}};
}

//! An object with exactly `properties`, all required unless listed in `optional`.
J object(const std::string& description, J properties,
         const std::vector<std::string>& optional = {}) {
  J required = J::array();
  for (const auto& [name, _] : properties.items()) {
    if (std::find(optional.begin(), optional.end(), name) == optional.end())
      required.push_back(name);
  }
  return {{"type", "object"},
          {"description", description},
          {"properties", std::move(properties)},
          {"required", std::move(required)},
          {"additionalProperties", false}};
}

J vec3(const std::string& description) {
  return object(
      description,
      {{"x", {{"type", "number"}}}, {"y", {{"type", "number"}}}, {"z", {{"type", "number"}}}});
}
J vec2(const std::string& description) {
  return object(description, {{"x", {{"type", "number"}}}, {"y", {{"type", "number"}}}});
}
J quaternion(const std::string& description) {
  return object(description, {{"w", {{"type", "number"}}},
                              {"x", {{"type", "number"}}},
                              {"y", {{"type", "number"}}},
                              {"z", {{"type", "number"}}}});
}

std::string top(const std::string& title, const std::string& description, J properties,
                const std::vector<std::string>& optional = {}) {
  J s = {{"$schema", "https://json-schema.org/draft/2020-12/schema"}, {"title", title}};
  const J body = object(description, std::move(properties), optional);
  for (const auto& [k, v] : body.items()) s[k] = v;
  return s.dump();
}

}  // namespace

std::string_view mav_truth() {
  static const std::string s = top(
      std::string(kMavTruth),
      "True state of one MAV after the physics step at the log time (field frame: origin at the "
      "arena centre, z up)",
      {{"p_world_m", vec3("position of the body origin (centre of mass) [m]")},
       {"v_world_m_s", vec3("velocity [m/s]")},
       {"q_world_body", quaternion("attitude, body (x forward, y left, z up) to world")},
       {"w_body_rad_s", vec3("angular rate in the body frame [rad/s]")},
       {"yaw_rad", number("heading of the body x axis, counter-clockwise from field +x [rad]")},
       {"a_world_m_s2", vec3("acceleration of the centre of mass over the last step [m/s^2]")},
       {"rotor_omega_rad_s",
        {{"type", "array"},
         {"items", {{"type", "number"}}},
         {"minItems", 4},
         {"maxItems", 4},
         {"description", "rotor speeds [rad/s]"}}},
       {"foot_switches", integer("foot switch bits, bit i = switch i closed (foot i/2)")},
       {"motors_on", boolean("motors spinning")},
       {"flight_status",
        integer("the simulated N1's DJI flight status (1 standby .. 5 finishing landing)")},
       {"battery_soc", number("usable charge left, 1 full .. 0 empty")}});
  return s;
}

std::string_view platform_truth() {
  static const std::string s =
      top(std::string(kPlatformTruth), "True state of the Challenge 1 landing platform",
          {{"p_world_m", vec3("centre of the landing surface [m]")},
           {"heading_rad", number("direction of travel, counter-clockwise from field +x [rad]")},
           {"speed_m_s", number("speed along the track [m/s]")},
           {"track_s_m", number("arc length driven along the figure eight [m]")}});
  return s;
}

std::string_view fc_broadcast() {
  static const std::string s = top(
      std::string(kFcBroadcast),
      "A DJI OPEN flight-data push (02:00) as the emulated N1 put it on the wire, decoded; an item "
      "is present only if its flag bit is set (docs/protocols/dji-open.md)",
      {{"flag", integer("items present, bit i = item i (0 time .. 11 control_device)")},
       {"time", object("item 0", {{"ticks", integer("time since start [1/400 s]")},
                                  {"ns", integer("nanoseconds part")},
                                  {"sync_flag", integer("hardware sync flag")}})},
       {"quaternion", quaternion("item 1: attitude, ground (north-east-down) to body")},
       {"acceleration", vec3("item 2: acceleration, ground frame north-east-up [m/s^2]")},
       {"velocity", object("item 3: velocity, ground frame north-east-up [m/s]",
                           {{"x", {{"type", "number"}}},
                            {"y", {{"type", "number"}}},
                            {"z", {{"type", "number"}}},
                            {"healthy", boolean("velocity valid")},
                            {"sensor_id", integer("source sensor")}})},
       {"angular_rate", vec3("item 4: angular rate, body frame [rad/s]")},
       {"position", object("item 5: position", {{"latitude_rad", number("WGS84 latitude [rad]")},
                                                {"longitude_rad", number("WGS84 longitude [rad]")},
                                                {"altitude_m", number("fused altitude [m]")},
                                                {"height_m", number("height above take-off [m]")},
                                                {"gps_health", integer("0 (none) .. 5 (best)")}})},
       {"magnetometer", object("item 6: raw magnetometer", {{"x", {{"type", "integer"}}},
                                                            {"y", {{"type", "integer"}}},
                                                            {"z", {{"type", "integer"}}}})},
       {"rc", object("item 7: RC channels, sticks +-10000, mode P -8000 A 0 F 8000, gear up "
                     "-10000 down -4545",
                     {{"roll", {{"type", "integer"}}},
                      {"pitch", {{"type", "integer"}}},
                      {"yaw", {{"type", "integer"}}},
                      {"throttle", {{"type", "integer"}}},
                      {"mode", {{"type", "integer"}}},
                      {"gear", {{"type", "integer"}}}})},
       {"gimbal", object("item 8: gimbal", {{"roll_deg", number("[deg]")},
                                            {"pitch_deg", number("[deg]")},
                                            {"yaw_deg", number("[deg]")},
                                            {"limit_bits", integer("limit flags")}})},
       {"flight_status", integer("item 9: 1 standby, 2 taking off, 3 in air, 4 landing, 5 "
                                 "finishing landing")},
       {"battery_pct", integer("item 10: battery [%]")},
       {"control_device",
        object("item 11: who flies the aircraft",
               {{"control_mode", integer("flight-controller control mode (the mode byte)")},
                {"device", integer("0 RC, 1 app, 2 onboard")},
                {"onboard_authority", boolean("the onboard computer holds control")},
                {"virtual_rc", boolean("virtual RC enabled")}})}},
      {"time", "quaternion", "acceleration", "velocity", "angular_rate", "position", "magnetometer",
       "rc", "gimbal", "flight_status", "battery_pct", "control_device"});
  return s;
}

std::string_view fc_movement() {
  static const std::string s = top(
      std::string(kFcMovement),
      "A movement-control frame (01:03) the emulated N1 accepted from the autonomy, as received "
      "(before clamping to the M100's limits)",
      {{"mode_byte", integer("the wire mode byte")},
       {"horizontal",
        {{"enum", J::array({"angle_deg", "velocity_m_s", "position_offset_m"})},
         {"description", "what x and y are (bits 7:6)"}}},
       {"vertical",
        {{"enum", J::array({"velocity_m_s", "height_m", "thrust_pct"})},
         {"description", "what z is (bits 5:4)"}}},
       {"yaw_mode",
        {{"enum", J::array({"angle_deg", "rate_deg_s"})}, {"description", "what yaw is (bit 3)"}}},
       {"frame",
        {{"enum", J::array({"ground", "body"})}, {"description", "frame of x and y (bits 2:1)"}}},
       {"stable", boolean("stable flag (bit 0)")},
       {"x", number("roll [deg] / velocity x [m/s] / offset x [m]")},
       {"y", number("pitch [deg] / velocity y [m/s] / offset y [m]")},
       {"z", number("climb [m/s] / height [m] / thrust [%]")},
       {"yaw", number("yaw [deg] or yaw rate [deg/s]")},
       {"clamped", boolean("a value was clamped to a limit")}});
  return s;
}

std::string_view device_counters() {
  static const std::string s = top(
      std::string(kDeviceCounters),
      "Cumulative traffic and error counters of one emulated device and its virtual serial link",
      {{"device", text("device name: fc (flight controller), feet (foot-switch bridge)")},
       {"link",
        object(
            "the pty link (both directions through line shapers)",
            {{"connected", boolean("the pty is open")},
             {"bytes_to_driver", integer("bytes written to the pty")},
             {"bytes_unread_dropped", integer("dropped while the pty buffer was full")},
             {"disconnects", integer("disconnect faults")},
             {"to_driver_lost", integer("bytes lost on the line, device to driver")},
             {"to_driver_corrupted", integer("bytes corrupted on the line, device to driver")},
             {"from_driver_lost", integer("bytes lost on the line, driver to device")},
             {"from_driver_corrupted", integer("bytes corrupted on the line, driver to device")}})},
       {"counters",
        {{"type", "object"},
         {"additionalProperties", {{"type", "integer"}}},
         {"description", "the device's own counters by name (docs/recording.md)"}}}});
  return s;
}

std::string_view downlink() {
  static const std::string s = top(
      std::string(kDownlink),
      "A telemetry downlink datagram of the autonomy (firmware_bridge/telemetry), decoded; logged "
      "at its flight-controller time",
      {{"seq", integer("counts from 0 per sender")},
       {"t_fc_s", number("flight-controller time of the sample [s]")},
       {"mission_state", text("state-machine state")},
       {"p_world_m", vec3("position estimate, field frame [m]")},
       {"v_world_m_s", vec3("velocity estimate [m/s]")},
       {"yaw_rad", number("heading estimate [rad]")},
       {"setpoint",
        object("last command to the flight controller", {{"roll_rad", number("[rad]")},
                                                         {"pitch_rad", number("[rad]")},
                                                         {"climb_m_s", number("up positive [m/s]")},
                                                         {"yaw_rate_rad_s", number("[rad/s]")}})},
       {"target", object("landing target estimate", {{"p_world_m", vec2("position [m]")},
                                                     {"v_world_m_s", vec2("velocity [m/s]")},
                                                     {"visible", boolean("seen in the frames")}})},
       {"detections",
        {{"type", "array"},
         {"items", object("a pattern detection the target filter accepted",
                          {{"camera", integer("camera id")},
                           {"t_fc_s", number("image time, flight-controller clock [s]")},
                           {"p_world_m", vec2("pattern centre, field frame [m]")},
                           {"confidence", number("overlay agreement [1]")},
                           {"tracking", boolean("found by the window search")}})},
         {"description", "detections since the previous message (the newest 16)"}}},
       {"height_offset_m", number("visual height correction added to the barometric height [m]")},
       {"events",
        {{"type", "array"},
         {"items", {{"type", "string"}}},
         {"description", "mission events since the previous message"}}}},
      {"target", "height_offset_m"});
  return s;
}

std::string_view mission_event() {
  static const std::string s = top(
      std::string(kMissionEvent),
      "A mission state the autonomy entered, or an event it reported, from the downlink; logged "
      "at the flight-controller time of the downlink message",
      {{"kind",
        {{"enum", J::array({"state", "event"})},
         {"description", "state: `name` was entered; event: `name` happened"}}},
       {"name",
        text("the state (takeoff, search, approach, land, ...) or event (first_detection, ...)")},
       {"previous", text("for a state: the state left (\"\" for the first)")},
       {"downlink_seq", integer("seq of the downlink message that reported it")}},
      {"previous"});
  return s;
}

std::string_view fault_event() {
  static const std::string s =
      top(std::string(kFaultEvent), "A scheduled fault changed phase (rig/faults)",
          {{"device", text("the device or sensor, e.g. mav1/lidar")},
           {"kind", text("the fault, as the scenario names it")},
           {"phase", text("e.g. begin, end")}});
  return s;
}

std::string_view payload_truth() {
  static const std::string s = top(
      std::string(kPayloadTruth),
      "A picking MAV's payload at the log time: the payload node's state and counters (what it "
      "puts on CAN and was commanded), the LIDAR's latest sample and the gripper's truth",
      {{"magnet_commanded", boolean("the node drives the magnet (the host's last command, unless "
                                    "timed out)")},
       {"magnet_on", boolean("truth: the gripper's electromagnet is energised")},
       {"holding", boolean("truth: the magnet holds a disk")},
       {"held", text("truth: the name of the disk held (empty: none)")},
       {"rod_switch_closed", boolean("truth: the rod is pushed in to the switch's travel")},
       {"rod_length_m", number("truth: ball joint to magnet face [m]")},
       {"bus_off", boolean("the node's CAN controller is bus-off (fault can_bus_off)")},
       {"lidar_distance_cm", integer("the LIDAR's distance register as the node sends it [cm]")},
       {"lidar_return", boolean("the LIDAR's status: a valid return (no invalid-signal bit)")},
       {"lidar_sunlight", boolean("truth: this range is a sunlight artefact (lidar_sunlight)")},
       {"lidar_true_range_m", number("truth: the beam's range to what it hits [m]; absent when "
                                     "nothing is within range")},
       {"status_sent", integer("status frames the node sent so far")},
       {"magnet_commands", integer("magnet commands the node applied so far")},
       {"command_timeouts", integer("times the node forced the magnet off for lack of commands")},
       {"rejected", integer("frames to the node it rejected")},
       {"dropped_bus_off", integer("frames made or heard while bus-off")}},
      {"lidar_true_range_m"});
  return s;
}

}  // namespace rig::record::schemas
