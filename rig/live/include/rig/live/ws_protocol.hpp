#pragma once
// The part of the Foxglove WebSocket protocol v1 (subprotocol
// `foxglove.websocket.v1`) that the live view speaks, from the protocol's
// specification (foxglove/ws-protocol, docs/spec.md; docs/live.md):
//
// server → client, JSON text: serverInfo, advertise, advertiseServices,
// status, serviceCallFailure; binary: Message Data (opcode 0x01, uint32 LE
// subscription id, uint64 LE timestamp [ns], the payload) and Service Call
// Response (opcode 0x03, uint32 LE service id, uint32 LE call id, uint32 LE
// encoding length, the encoding, the payload).
// client → server, JSON text: subscribe, unsubscribe; binary: Service Call
// Request (opcode 0x02, laid out as the response). Everything else a client
// sends is answered with a status message and counted (LiveServer).
//
// Pure functions: the WebSocket framing itself is Boost.Beast's (live_server.cpp).

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace rig::live {

//! The WebSocket subprotocol a client must offer.
inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
//! Opcode of a server's binary Message Data frame.
inline constexpr std::uint8_t kMessageDataOpcode = 0x01;
//! Bytes of a Message Data frame before the payload (opcode, subscription id, timestamp).
inline constexpr std::size_t kMessageDataHeaderBytes = 1 + 4 + 8;

//! A channel as advertised: the recording's channel, JSON messages with a JSON schema.
struct ChannelInfo {
  std::uint32_t id = 0;
  std::string topic{}, schema_name{}, schema{};
};

//! Status levels of the protocol.
enum class StatusLevel { info = 0, warning = 1, error = 2 };

//! A Message Data frame: opcode 0x01, `subscription_id` and `timestamp_ns` little-endian, payload.
std::string message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                               std::string_view payload);

//! Opcode of a client's binary Service Call Request.
inline constexpr std::uint8_t kServiceCallRequestOpcode = 0x02;
//! Opcode of a server's binary Service Call Response.
inline constexpr std::uint8_t kServiceCallResponseOpcode = 0x03;
//! The capability a server with services announces.
inline constexpr std::string_view kServicesCapability = "services";

//! The serverInfo message: `name`, metadata {}, sessionId; with `services`,
//! capabilities ["services"] and supportedEncodings ["json"] (the encoding of
//! service requests and responses), else both empty.
std::string server_info_json(std::string_view name, std::string_view session_id,
                             bool services = false);
//! An advertise message of `channels` (encoding "json", schemaEncoding "jsonschema").
std::string advertise_json(const std::vector<ChannelInfo>& channels);
//! A status message.
std::string status_json(StatusLevel level, std::string_view message);

//! A service as advertised: JSON requests and responses with JSON schemas.
struct ServiceInfo {
  std::uint32_t id = 0;
  std::string name{}, type{}, request_schema{}, response_schema{};
};
//! An advertiseServices message (request and response definitions, encoding
//! "json", schemaEncoding "jsonschema"; also the older requestSchema/responseSchema).
std::string advertise_services_json(const std::vector<ServiceInfo>& services);
//! A serviceCallFailure message.
std::string service_call_failure_json(std::uint32_t service_id, std::uint32_t call_id,
                                      std::string_view message);
//! A Service Call Response frame (opcode 0x03).
std::string service_call_response_frame(std::uint32_t service_id, std::uint32_t call_id,
                                        std::string_view encoding, std::string_view payload);

//! One subscription a client asks for.
struct Subscription {
  std::uint32_t id = 0;
  std::uint32_t channel_id = 0;
};
//! A subscribe request.
struct SubscribeRequest {
  std::vector<Subscription> subscriptions{};
};
//! An unsubscribe request.
struct UnsubscribeRequest {
  std::vector<std::uint32_t> subscription_ids{};
};
//! A text message the server does not accept, and why (sent back as a status).
struct BadRequest {
  std::string why{};
};
using ClientRequest = std::variant<SubscribeRequest, UnsubscribeRequest, BadRequest>;

//! Parses a client's text message. Never throws: malformed JSON, a missing or
//! unknown `op`, fields of the wrong type or out of the uint32 range give a BadRequest.
ClientRequest parse_client_text(std::string_view text);

//! A client's Service Call Request.
struct ServiceCallRequest {
  std::uint32_t service_id = 0, call_id = 0;
  std::string encoding{}, payload{};
};
//! Parses a client's binary message as a Service Call Request. Never throws:
//! another opcode, or a frame shorter than its header or its encoding, gives a BadRequest.
std::variant<ServiceCallRequest, BadRequest> parse_client_binary(std::string_view bytes);

}  // namespace rig::live
