#pragma once
// The part of the Foxglove WebSocket protocol v1 (subprotocol
// `foxglove.websocket.v1`) that the live view speaks, from the protocol's
// specification (foxglove/ws-protocol, docs/spec.md; docs/live.md):
//
// server → client, JSON text: serverInfo (no optional capability), advertise,
// status; binary: Message Data (opcode 0x01, uint32 LE subscription id, uint64
// LE timestamp [ns], the payload).
// client → server, JSON text: subscribe, unsubscribe. Everything else a client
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

//! The serverInfo message: `name`, capabilities [], supportedEncodings [], metadata {}, sessionId.
std::string server_info_json(std::string_view name, std::string_view session_id);
//! An advertise message of `channels` (encoding "json", schemaEncoding "jsonschema").
std::string advertise_json(const std::vector<ChannelInfo>& channels);
//! A status message.
std::string status_json(StatusLevel level, std::string_view message);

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

}  // namespace rig::live
