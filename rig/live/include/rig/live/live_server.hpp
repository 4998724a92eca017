#pragma once
// The live view of a run (`rig run --live`, `rig serve --live`; docs/live.md):
// a WebSocket server speaking the Foxglove WebSocket protocol
// (ws_protocol.hpp) that publishes the recording's channels as they are
// written. It is a RecorderTap: RunRecording hands it every channel and message.
//
// Threads. The recorder's thread (the run's period pump) only copies a
// message into the bounded queue of each client subscribed to its channel,
// and drops and counts it when that queue is full: a slow or stalled client
// loses messages, it never slows the run. One I/O thread (Boost.Asio) accepts,
// reads the clients' requests and writes the queues out (Boost.Beast does the
// WebSocket framing). A client that does not offer the subprotocol is refused
// (HTTP 400); a bad request is answered with a status message and counted.
//
// Services (docs/live.md): add_service() offers one to every client; a Service
// Call Request is handed to its handler on the I/O thread, whose reply (from
// any thread, once) goes back as a Service Call Response or serviceCallFailure.
//
// The page: a GET that is not a WebSocket upgrade is answered with the
// viewer page that ships with the rig (web_assets.hpp, rig/live/web/).
//
// Latched: a channel of schema foxglove.SceneUpdate (/scene, written once at
// the start) keeps its last message and sends it to each new subscriber, so a
// viewer that connects late still gets the scene.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "rig/record/recorder.hpp"

namespace rig::live {

//! Where to listen: an IPv4 or IPv6 address and a TCP port (0: any free port).
struct ListenAddress {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8765;
};
//! The default of --live: loopback, Foxglove's usual port.
inline constexpr std::string_view kDefaultLiveAddress = "127.0.0.1:8765";
//! Parses "HOST:PORT", ":PORT" (loopback), "[V6]:PORT" or "PORT"; throws
//! std::invalid_argument saying what was expected.
ListenAddress parse_listen_address(std::string_view text);

//! Tunables (models/live/live_server.yaml).
struct LiveServerOptions {
  ListenAddress listen{};
  std::size_t queue_messages = 1000;              //!< per client: messages waiting at most
  std::size_t queue_bytes = 16u << 20;            //!< per client: bytes waiting at most
  std::size_t socket_send_buffer_bytes = 262144;  //!< SO_SNDBUF of a client's socket
  std::size_t max_client_message_bytes = 65536;   //!< a longer client message closes it
  std::string server_name = "hilrig rig";         //!< serverInfo's name
};
//! Reads the queue and message limits from models_dir/live/live_server.yaml
//! (throws firmware_bridge::params::ParameterError); `listen` is left as given.
LiveServerOptions load_live_server_options(const std::filesystem::path& models_dir,
                                           ListenAddress listen);

//! What the server did (result.json's "live").
struct LiveStats {
  std::uint64_t clients = 0;           //!< WebSocket sessions accepted
  std::uint64_t messages_sent = 0;     //!< Message Data frames written out
  std::uint64_t messages_dropped = 0;  //!< not sent: queue full, or still queued at stop()
  std::uint64_t bytes_sent = 0;        //!< WebSocket payload bytes written (text and binary)
  std::uint64_t client_errors = 0;     //!< refused handshakes, bad requests, broken connections
  std::uint64_t pages_served = 0;      //!< HTTP GETs answered with a file of the page
  std::uint64_t service_calls = 0;     //!< Service Call Requests handed to a service
  std::uint64_t service_failures = 0;  //!< of those, answered with serviceCallFailure
};

//! A service's answer: `ok` with a JSON response, else a failure saying why.
struct ServiceReply {
  bool ok = false;
  std::string text{};  //!< the response JSON, or the failure's message
};
//! Sends a call's reply; callable from any thread, once (later calls do nothing).
using ServiceResponder = std::function<void(ServiceReply)>;
//! Handles a call on the I/O thread: the request's JSON text, and where the reply goes.
using ServiceHandler = std::function<void(std::string request_json, ServiceResponder reply)>;

//! A service to offer (advertiseServices): its name, type and JSON schemas.
struct ServiceDefinition {
  std::string name{}, type{}, request_schema{}, response_schema{};
};

class LiveServer final : public record::RecorderTap {
 public:
  //! Binds and listens (throws std::system_error naming the address), then
  //! starts the I/O thread.
  explicit LiveServer(LiveServerOptions options);
  //! stop().
  ~LiveServer() override;
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  //! "ws://HOST:PORT" of the address actually bound.
  std::string url() const;
  //! The port actually bound.
  std::uint16_t port() const;

  //! Closes every connection and ends the I/O thread; what was still queued
  //! counts as dropped. Idempotent.
  void stop();

  //! Offers a service to every client that connects from now on (call it
  //! before the run starts; a client already connected is not told).
  void add_service(ServiceDefinition definition, ServiceHandler handler);

  //! Waits until some client has subscribed to a channel, or `timeout` passed;
  //! true if one has (`rig run --live-wait`).
  bool wait_for_subscriber(std::chrono::milliseconds timeout);

  //! Counters so far (consistent after stop()).
  LiveStats stats() const;
  //! stats() as result.json's "live" object, with "url".
  std::string stats_json() const;

  // record::RecorderTap, on the recorder's thread.
  void channel_added(record::ChannelId id, std::string_view topic, std::string_view schema_name,
                     std::string_view json_schema) override;
  void message_written(record::ChannelId channel, std::uint64_t log_time_ns,
                       std::string_view json_payload) override;

  //! The server's state and its sessions (live_server.cpp).
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace rig::live
