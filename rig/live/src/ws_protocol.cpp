#include "rig/live/ws_protocol.hpp"

#include <concepts>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "firmware_bridge/bytes/little_endian.hpp"

namespace rig::live {

using nlohmann::json;

namespace {

// The project's little-endian codec (firmware_bridge/bytes) on std::string bytes.
template <std::integral T>
void append_le(std::string& out, T value) {
  std::uint8_t bytes[sizeof(T)];
  firmware_bridge::bytes::store_le(bytes, value);
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

std::uint32_t load_u32_le(std::string_view bytes, std::size_t at) {
  return firmware_bridge::bytes::load_le<std::uint32_t>(
      reinterpret_cast<const std::uint8_t*>(bytes.data() + at));
}

// A JSON number that is a whole uint32, else nothing.
std::optional<std::uint32_t> as_uint32(const json& j) {
  if (j.is_number_unsigned() && j.get<std::uint64_t>() <= std::numeric_limits<std::uint32_t>::max())
    return static_cast<std::uint32_t>(j.get<std::uint64_t>());
  if (j.is_number_float()) {  // JavaScript clients send every number as a double
    const double d = j.get<double>();
    if (d >= 0 && d <= std::numeric_limits<std::uint32_t>::max() &&
        d == static_cast<double>(static_cast<std::uint32_t>(d)))
      return static_cast<std::uint32_t>(d);
  }
  return std::nullopt;
}

ClientRequest parse_subscribe(const json& j) {
  const auto it = j.find("subscriptions");
  if (it == j.end() || !it->is_array())
    return BadRequest{"subscribe without a subscriptions array"};
  SubscribeRequest r;
  for (const auto& s : *it) {
    if (!s.is_object() || !s.contains("id") || !s.contains("channelId"))
      return BadRequest{"subscribe: each subscription needs id and channelId"};
    const auto id = as_uint32(s["id"]), channel = as_uint32(s["channelId"]);
    if (!id || !channel)
      return BadRequest{"subscribe: id and channelId must be whole numbers in 0..2^32-1"};
    r.subscriptions.push_back({*id, *channel});
  }
  return r;
}

ClientRequest parse_unsubscribe(const json& j) {
  const auto it = j.find("subscriptionIds");
  if (it == j.end() || !it->is_array())
    return BadRequest{"unsubscribe without a subscriptionIds array"};
  UnsubscribeRequest r;
  for (const auto& s : *it) {
    const auto id = as_uint32(s);
    if (!id) return BadRequest{"unsubscribe: subscription ids must be whole numbers in 0..2^32-1"};
    r.subscription_ids.push_back(*id);
  }
  return r;
}

}  // namespace

std::string message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                               std::string_view payload) {
  std::string out;
  out.reserve(kMessageDataHeaderBytes + payload.size());
  out.push_back(static_cast<char>(kMessageDataOpcode));
  append_le(out, subscription_id);
  append_le(out, timestamp_ns);
  out.append(payload);
  return out;
}

std::string server_info_json(std::string_view name, std::string_view session_id, bool services) {
  const json capabilities = services ? json::array({kServicesCapability}) : json::array();
  const json encodings = services ? json::array({"json"}) : json::array();
  return json{{"op", "serverInfo"},           {"name", name},
              {"capabilities", capabilities}, {"supportedEncodings", encodings},
              {"metadata", json::object()},   {"sessionId", session_id}}
      .dump();
}

std::string advertise_json(const std::vector<ChannelInfo>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "jsonschema"}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status_json(StatusLevel level, std::string_view message) {
  // The message may quote what a client sent: bytes that are not UTF-8 are replaced, not thrown.
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::string advertise_services_json(const std::vector<ServiceInfo>& services) {
  json list = json::array();
  for (const auto& s : services) {
    const auto definition = [&](const std::string& suffix, const std::string& schema) {
      return json{{"encoding", "json"},
                  {"schemaName", s.type + suffix},
                  {"schemaEncoding", "jsonschema"},
                  {"schema", schema}};
    };
    list.push_back({{"id", s.id},
                    {"name", s.name},
                    {"type", s.type},
                    {"request", definition("_Request", s.request_schema)},
                    {"response", definition("_Response", s.response_schema)},
                    {"requestSchema", s.request_schema},
                    {"responseSchema", s.response_schema}});
  }
  return json{{"op", "advertiseServices"}, {"services", list}}.dump();
}

std::string service_call_failure_json(std::uint32_t service_id, std::uint32_t call_id,
                                      std::string_view message) {
  return json{{"op", "serviceCallFailure"},
              {"serviceId", service_id},
              {"callId", call_id},
              {"message", message}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string service_call_response_frame(std::uint32_t service_id, std::uint32_t call_id,
                                        std::string_view encoding, std::string_view payload) {
  std::string out;
  out.reserve(1 + 12 + encoding.size() + payload.size());
  out.push_back(static_cast<char>(kServiceCallResponseOpcode));
  append_le(out, service_id);
  append_le(out, call_id);
  append_le(out, static_cast<std::uint32_t>(encoding.size()));
  out.append(encoding);
  out.append(payload);
  return out;
}

std::variant<ServiceCallRequest, BadRequest> parse_client_binary(std::string_view bytes) {
  if (bytes.empty()) return BadRequest{"an empty binary message"};
  if (static_cast<std::uint8_t>(bytes[0]) != kServiceCallRequestOpcode)
    return BadRequest{"binary opcode " + std::to_string(static_cast<std::uint8_t>(bytes[0])) +
                      " is not accepted (only 2, Service Call Request; no clientPublish)"};
  constexpr std::size_t kHeader = 1 + 4 + 4 + 4;
  if (bytes.size() < kHeader)
    return BadRequest{"a Service Call Request shorter than its 13-byte header"};
  ServiceCallRequest r;
  r.service_id = load_u32_le(bytes, 1);
  r.call_id = load_u32_le(bytes, 5);
  const std::uint64_t encoding_length = load_u32_le(bytes, 9);
  if (encoding_length > bytes.size() - kHeader)
    return BadRequest{"a Service Call Request whose encoding length runs past its end"};
  r.encoding = std::string(bytes.substr(kHeader, encoding_length));
  r.payload = std::string(bytes.substr(kHeader + encoding_length));
  return r;
}

ClientRequest parse_client_text(std::string_view text) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return BadRequest{"not JSON"};
  if (!j.is_object()) return BadRequest{"not a JSON object"};
  const auto op = j.find("op");
  if (op == j.end() || !op->is_string()) return BadRequest{"no op"};
  const auto& name = op->get_ref<const std::string&>();
  if (name == "subscribe") return parse_subscribe(j);
  if (name == "unsubscribe") return parse_unsubscribe(j);
  return BadRequest{"unsupported op '" + name +
                    "' (this server's only optional capability is services)"};
}

}  // namespace rig::live
