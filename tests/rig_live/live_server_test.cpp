// The live server in-process on a loopback port, fed as RunRecording feeds it
// (channel_added, message_written), seen through a real WebSocket client
// (Boost.Beast's client side): the handshake with and without the Foxglove
// subprotocol, serverInfo and advertise on connect, subscriptions, Message
// Data frames carrying exactly what was written, the latched scene, every kind
// of bad client message answered with a status and counted, and a client that
// stops reading losing messages (counted) while message_written never waits.
#include "rig/live/live_server.hpp"

#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "rig/live/web_assets.hpp"
#include "rig/live/ws_protocol.hpp"
#include "ws_test_client.hpp"

namespace {

using namespace rig::live;
using nlohmann::json;
using rig::live::testing::handshake_status;
using rig::live::testing::WsTestClient;

// One HTTP request on its own connection; the whole answer (the server closes).
std::string http_get(std::uint16_t port, const std::string& method, const std::string& target) {
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::socket socket(ioc);
  socket.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  const std::string request = method + " " + target + " HTTP/1.1\r\nHost: x\r\n\r\n";
  boost::asio::write(socket, boost::asio::buffer(request));
  std::string reply;
  boost::system::error_code ec;
  boost::asio::read(socket, boost::asio::dynamic_buffer(reply), ec);  // to the close
  return reply;
}

// A client's Service Call Request as the spec lays it out (opcode 0x02, LE ids,
// LE encoding length, the encoding, the payload), written out here byte by byte.
std::string service_call_request(std::uint32_t service, std::uint32_t call,
                                 const std::string& encoding, const std::string& payload) {
  std::string out(1, '\x02');
  for (const std::uint32_t v : {service, call, static_cast<std::uint32_t>(encoding.size())})
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  return out + encoding + payload;
}

LiveServerOptions loopback_any_port() {
  LiveServerOptions o;
  o.listen = parse_listen_address("127.0.0.1:0");
  return o;
}

// A server with the channels of a small recording: /truth/mav1 and a latched /scene.
class LiveServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<LiveServer>(options_);
    server_->channel_added(1, "/truth/mav1", "rig.MavTruth", R"({"type":"object"})");
    server_->channel_added(2, "/scene", "foxglove.SceneUpdate", R"({"type":"object","x":1})");
    server_->message_written(2, 0, R"({"entities":[]})");  // before anyone connects
  }
  // Connects, checks serverInfo and advertise, subscribes `subscription` to /scene
  // and waits for the latched scene: after it the subscription is in force.
  std::unique_ptr<WsTestClient> connect_and_sync(std::uint32_t scene_subscription,
                                                 int receive_buffer = 0) {
    auto c =
        std::make_unique<WsTestClient>(server_->port(), std::string(kSubprotocol), receive_buffer);
    EXPECT_EQ(c->read_json()["op"], "serverInfo");
    EXPECT_EQ(c->read_json()["op"], "advertise");
    c->send_text(json{{"op", "subscribe"},
                      {"subscriptions", {{{"id", scene_subscription}, {"channelId", 2}}}}}
                     .dump());
    const auto scene = c->read();
    EXPECT_TRUE(scene.binary);
    EXPECT_EQ(scene.bytes, message_data_frame(scene_subscription, 0, R"({"entities":[]})"));
    return c;
  }
  // The next text message, which must be a status of level error.
  static std::string expect_error_status(WsTestClient& c) {
    const json j = c.read_json();
    EXPECT_EQ(j["op"], "status") << j.dump();
    EXPECT_EQ(j["level"], 2) << j.dump();
    return j.value("message", "");
  }

  LiveServerOptions options_ = loopback_any_port();
  std::unique_ptr<LiveServer> server_;
};

TEST_F(LiveServerTest, SendsServerInfoAndAdvertisesEveryChannelOnConnect) {
  WsTestClient c(server_->port(), std::string(kSubprotocol));
  EXPECT_EQ(std::string(c.response()[boost::beast::http::field::sec_websocket_protocol]),
            kSubprotocol);
  const json info = c.read_json();
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["capabilities"], json::array());
  EXPECT_TRUE(info["sessionId"].is_string());
  const json ad = c.read_json();
  ASSERT_EQ(ad["op"], "advertise");
  ASSERT_EQ(ad["channels"].size(), 2u);
  EXPECT_EQ(ad["channels"][0]["topic"], "/truth/mav1");
  EXPECT_EQ(ad["channels"][1]["schema"], R"({"type":"object","x":1})");
  EXPECT_EQ(server_->url(), "ws://127.0.0.1:" + std::to_string(server_->port()));
}

TEST_F(LiveServerTest, PublishesWhatIsWrittenToSubscribersOnly) {
  auto c = connect_and_sync(10);
  server_->message_written(1, 20'000'000, R"({"t":1})");  // not subscribed: nothing
  c->send_text(R"({"op":"subscribe","subscriptions":[{"id":11,"channelId":1}]})");
  // A later channel: advertised to connected clients; an unsubscribe and a
  // resubscribe to /scene resend the latched scene, which says when both are done.
  server_->channel_added(3, "/log", "foxglove.Log", "{}");
  const json ad = c->read_json();
  EXPECT_EQ(ad["op"], "advertise");
  EXPECT_EQ(ad["channels"].at(0)["topic"], "/log");
  c->send_text(R"({"op":"unsubscribe","subscriptionIds":[10]})");
  c->send_text(R"({"op":"subscribe","subscriptions":[{"id":10,"channelId":2}]})");
  EXPECT_EQ(c->read().bytes, message_data_frame(10, 0, R"({"entities":[]})"));
  server_->message_written(1, 40'000'000, R"({"t":2})");
  server_->message_written(3, 40'000'000, R"({"log":1})");  // not subscribed
  server_->message_written(1, 60'000'000, R"({"t":3})");
  EXPECT_EQ(c->read().bytes, message_data_frame(11, 40'000'000, R"({"t":2})"));
  EXPECT_EQ(c->read().bytes, message_data_frame(11, 60'000'000, R"({"t":3})"));
  server_->stop();
  const auto s = server_->stats();
  EXPECT_EQ(s.clients, 1u);
  EXPECT_EQ(s.messages_sent, 4u);  // two scenes, two truths
  EXPECT_EQ(s.messages_dropped, 0u);
  EXPECT_EQ(s.client_errors, 0u);
  EXPECT_GT(s.bytes_sent, 0u);
}

TEST_F(LiveServerTest, RefusesAClientThatDoesNotOfferTheSubprotocol) {
  EXPECT_EQ(handshake_status(server_->port(), std::nullopt), 400u);
  EXPECT_EQ(handshake_status(server_->port(), std::string("foxglove.websocket.v2, json")), 400u);
  EXPECT_EQ(handshake_status(server_->port(), std::string("json, foxglove.websocket.v1")), 101u);
  // Not a WebSocket upgrade: a POST is refused.
  EXPECT_EQ(http_get(server_->port(), "POST", "/").substr(0, 12), "HTTP/1.1 400");
  // Still serving.
  auto c = connect_and_sync(1);
  server_->stop();
  EXPECT_EQ(server_->stats().client_errors, 3u);  // the two refused handshakes and the POST
}

// A GET that is not an upgrade gets the viewer page's files (rig/live/web/), or 404.
TEST_F(LiveServerTest, ServesTheViewerPageOverPlainHttp) {
  const std::string index = http_get(server_->port(), "GET", "/");
  EXPECT_EQ(index.substr(0, 12), "HTTP/1.1 200");
  EXPECT_NE(index.find("Content-Type: text/html"), std::string::npos) << index.substr(0, 300);
  EXPECT_NE(index.find("<script src=\"view.js\">"), std::string::npos);
  const std::string script = http_get(server_->port(), "GET", "/view.js?v=1");
  EXPECT_EQ(script.substr(0, 12), "HTTP/1.1 200");
  EXPECT_NE(script.find("text/javascript"), std::string::npos);
  EXPECT_NE(script.find("foxglove.websocket.v1"), std::string::npos);
  EXPECT_EQ(http_get(server_->port(), "GET", "/favicon.ico").substr(0, 12), "HTTP/1.1 404");
  for (const auto& asset : web_assets()) {
    EXPECT_EQ(find_web_asset(asset.path), &asset);
    EXPECT_FALSE(asset.body.empty()) << asset.path;
  }
  server_->stop();
  EXPECT_EQ(server_->stats().pages_served, 2u);
  EXPECT_EQ(server_->stats().client_errors, 0u);  // a missing file is not the client's fault
}

// Services (spec: advertiseServices, Service Call Request/Response,
// serviceCallFailure): the handler gets the request's payload on the I/O
// thread and answers from another thread; what is not a call of a service it
// has is refused with serviceCallFailure.
TEST_F(LiveServerTest, CallsAServiceAndSendsItsResponseOrFailure) {
  server_->add_service({"rig.echo", "test/Echo", R"({"type":"object"})", R"({"type":"object"})"},
                       [](std::string request, ServiceResponder reply) {
                         std::thread([request, reply] {
                           if (request == "\"fail\"") return reply({false, "asked to fail"});
                           reply({true, R"({"echo":)" + request + "}"});
                           reply({true, "a second reply is ignored"});
                         }).detach();
                       });
  WsTestClient c(server_->port(), std::string(kSubprotocol));
  const json info = c.read_json();
  EXPECT_EQ(info["capabilities"], json::array({"services"}));
  EXPECT_EQ(info["supportedEncodings"], json::array({"json"}));
  const json services = c.read_json();
  ASSERT_EQ(services["op"], "advertiseServices");
  ASSERT_EQ(services["services"].size(), 1u);
  const std::uint32_t id = services["services"][0]["id"];
  EXPECT_EQ(services["services"][0]["name"], "rig.echo");
  EXPECT_EQ(c.read_json()["op"], "advertise");

  c.send_binary(service_call_request(id, 7, "json", "[1,2]"));
  const auto response = c.read();
  ASSERT_TRUE(response.binary);
  EXPECT_EQ(response.bytes, service_call_response_frame(id, 7, "json", R"({"echo":[1,2]})"));

  c.send_binary(service_call_request(id, 8, "json", "\"fail\""));
  json failure = c.read_json();
  EXPECT_EQ(failure["op"], "serviceCallFailure");
  EXPECT_EQ(failure["serviceId"], id);
  EXPECT_EQ(failure["callId"], 8);
  EXPECT_EQ(failure["message"], "asked to fail");

  c.send_binary(service_call_request(id + 5, 9, "json", "{}"));  // no such service
  failure = c.read_json();
  EXPECT_EQ(failure["callId"], 9);
  EXPECT_NE(failure["message"].get<std::string>().find("no service"), std::string::npos);
  c.send_binary(service_call_request(id, 10, "cbor", "{}"));  // not our encoding
  EXPECT_NE(c.read_json()["message"].get<std::string>().find("cbor"), std::string::npos);
  c.send_binary(std::string("\x02\x01\x00", 3));  // shorter than the header
  EXPECT_EQ(expect_error_status(c).find("shorter") != std::string::npos, true);
  server_->stop();
  const auto s = server_->stats();
  EXPECT_EQ(s.service_calls, 2u);
  EXPECT_EQ(s.service_failures, 1u);
  EXPECT_EQ(s.client_errors, 3u);  // the unknown service, the encoding, the short frame
}

TEST_F(LiveServerTest, WaitsForASubscriberOrGivesUp) {
  EXPECT_FALSE(server_->wait_for_subscriber(std::chrono::milliseconds(50)));
  std::thread viewer([this] { auto c = connect_and_sync(1); });
  EXPECT_TRUE(server_->wait_for_subscriber(std::chrono::seconds(10)));
  viewer.join();
}

TEST_F(LiveServerTest, AnswersEveryBadRequestWithAStatusAndCountsIt) {
  auto c = connect_and_sync(5);
  const std::vector<std::string> bad = {
      "not json",
      R"({"op":"fetchAsset","uri":"package://x","requestId":1})",
      R"({"op":"subscribe","subscriptions":[{"id":6,"channelId":99}]})",  // no such channel
      R"({"op":"subscribe","subscriptions":[{"id":5,"channelId":1}]})",   // id in use
      R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":2}]})",   // channel twice
      R"({"op":"unsubscribe","subscriptionIds":[42]})",
      R"({"op":"subscribe","subscriptions":[{"id":-3,"channelId":1}]})",
  };
  for (const auto& text : bad) {
    c->send_text(text);
    EXPECT_FALSE(expect_error_status(*c).empty()) << text;
  }
  c->send_binary(std::string("\x01\x00\x00\x00\x00{}", 7));  // Client Message Data: not offered
  EXPECT_NE(expect_error_status(*c).find("binary"), std::string::npos);
  // The connection still works.
  c->send_text(R"({"op":"subscribe","subscriptions":[{"id":8,"channelId":1}]})");
  c->send_text(R"({"op":"unsubscribe","subscriptionIds":[5]})");
  c->send_text(R"({"op":"subscribe","subscriptions":[{"id":9,"channelId":2}]})");
  EXPECT_EQ(c->read().bytes, message_data_frame(9, 0, R"({"entities":[]})"));
  server_->message_written(1, 5, "{}");
  EXPECT_EQ(c->read().bytes, message_data_frame(8, 5, "{}"));
  // A message longer than max_client_message_bytes closes that connection only.
  c->send_text(std::string(options_.max_client_message_bytes + 1, ' '));
  EXPECT_THROW(c->read(), boost::beast::system_error);
  auto other = connect_and_sync(1);
  server_->stop();
  EXPECT_EQ(server_->stats().client_errors, bad.size() + 2);  // the binary, the long one
  EXPECT_EQ(server_->stats().clients, 2u);
}

// The writer's side never waits for a client: a client that stops reading
// fills its queue and loses what follows, counted; every message written to it
// is either sent or dropped.
TEST_F(LiveServerTest, AStalledClientLosesMessagesCountedAndNeverBlocksTheWriter) {
  auto c = connect_and_sync(1, /*receive_buffer=*/4096);
  c->send_text(R"({"op":"subscribe","subscriptions":[{"id":2,"channelId":1}]})");
  c->send_text(R"({"op":"unsubscribe","subscriptionIds":[1]})");
  c->send_text(R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":2}]})");
  EXPECT_EQ(c->read().bytes, message_data_frame(3, 0, R"({"entities":[]})"));  // all taken
  const std::string payload = "{\"pad\":\"" + std::string(10'000, 'x') + "\"}";
  const int written = 3000;  // 30 MB: more than any socket buffer and the queue together
  for (int i = 0; i < written; ++i) server_->message_written(1, i, payload);
  server_->stop();
  const auto s = server_->stats();
  EXPECT_GT(s.messages_dropped, 0u);
  EXPECT_EQ(s.messages_sent + s.messages_dropped, written + 2u);  // + the latched scenes
  EXPECT_LT(s.messages_sent, static_cast<std::uint64_t>(written));
}

TEST(LiveServer, NamesTheAddressItCannotListenOn) {
  LiveServerOptions o = loopback_any_port();
  LiveServer first(o);
  o.listen.port = first.port();
  try {
    LiveServer second(o);
    ADD_FAILURE() << "a second server on the same port";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(first.port())),
              std::string::npos)
        << e.what();
  }
}

TEST(LiveServer, ReadsItsLimitsFromTheModels) {
  const auto o = load_live_server_options(std::string(HILRIG_TEST_SOURCE_DIR) + "/models",
                                          parse_listen_address(":0"));
  EXPECT_GT(o.queue_messages, 0u);
  EXPECT_GT(o.queue_bytes, 0u);
  EXPECT_EQ(o.listen.port, 0);
}

}  // namespace
