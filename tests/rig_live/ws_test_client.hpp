#pragma once
// A blocking WebSocket client for the live-view tests (Boost.Beast's client
// side over a plain TCP socket): the handshake with or without the Foxglove
// subprotocol, text and binary messages, and a receive buffer made small on
// request so a client that stops reading stalls the server's writes quickly.
#include <sys/socket.h>
#include <sys/time.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>  // before Asio, whose awaitable.hpp uses std::exchange without it

namespace rig::live::testing {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;

//! One message read from the server.
struct Received {
  bool binary = false;
  std::string bytes{};
};

class WsTestClient {
 public:
  //! Connects to 127.0.0.1:`port` and does the handshake offering `subprotocol`
  //! (none: offers nothing). `receive_buffer_bytes` > 0 sets SO_RCVBUF before
  //! connecting. Reads time out after 10 s. Throws beast::system_error when the
  //! server refuses (websocket::error::upgrade_declined; response() has its answer).
  explicit WsTestClient(std::uint16_t port, std::optional<std::string> subprotocol,
                        int receive_buffer_bytes = 0)
      : ws_(ioc_) {
    auto& socket = ws_.next_layer();
    socket.open(asio::ip::tcp::v4());
    if (receive_buffer_bytes > 0)
      socket.set_option(asio::socket_base::receive_buffer_size(receive_buffer_bytes));
    timeval timeout{.tv_sec = 10, .tv_usec = 0};
    ::setsockopt(socket.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    socket.connect({asio::ip::make_address("127.0.0.1"), port});
    socket.set_option(asio::ip::tcp::no_delay(true));
    ws_.set_option(websocket::stream_base::decorator([subprotocol](websocket::request_type& req) {
      if (subprotocol) req.set(beast::http::field::sec_websocket_protocol, *subprotocol);
    }));
    ws_.handshake(response_, "127.0.0.1:" + std::to_string(port), "/");
  }

  //! The server's answer to the handshake.
  const websocket::response_type& response() const { return response_; }

  //! The next message (throws on a closed connection or after the read timeout).
  Received read() {
    beast::flat_buffer buffer;
    ws_.read(buffer);
    return {.binary = ws_.got_binary(), .bytes = beast::buffers_to_string(buffer.data())};
  }
  //! The next message, which must be a JSON text message.
  nlohmann::json read_json() {
    const auto r = read();
    if (r.binary) throw std::runtime_error("expected a text message, got a binary one");
    return nlohmann::json::parse(r.bytes);
  }
  void send_text(const std::string& text) {
    ws_.text(true);
    ws_.write(asio::buffer(text));
  }
  void send_binary(const std::string& bytes) {
    ws_.binary(true);
    ws_.write(asio::buffer(bytes));
  }

 private:
  asio::io_context ioc_;
  websocket::stream<asio::ip::tcp::socket> ws_;
  websocket::response_type response_;
};

//! The HTTP status the server answers a WebSocket upgrade request offering
//! `subprotocol` (none: no Sec-WebSocket-Protocol header) with: 101 accepted,
//! 400 refused. (Beast's own client handshake does not keep a declined answer.)
inline unsigned handshake_status(std::uint16_t port, std::optional<std::string> subprotocol) {
  namespace http = beast::http;
  asio::io_context ioc;
  asio::ip::tcp::socket socket(ioc);
  socket.connect({asio::ip::make_address("127.0.0.1"), port});
  http::request<http::empty_body> request{http::verb::get, "/", 11};
  request.set(http::field::host, "127.0.0.1");
  request.set(http::field::upgrade, "websocket");
  request.set(http::field::connection, "Upgrade");
  request.set(http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");  // RFC 6455's example
  request.set(http::field::sec_websocket_version, "13");
  if (subprotocol) request.set(http::field::sec_websocket_protocol, *subprotocol);
  http::write(socket, request);
  beast::flat_buffer buffer;
  http::response<http::string_body> response;
  http::read(socket, buffer, response);
  return response.result_int();
}

}  // namespace rig::live::testing
