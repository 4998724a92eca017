// The protocol's messages against the Foxglove WebSocket protocol v1
// specification (foxglove/ws-protocol, docs/spec.md): the byte layout of a
// Message Data frame from the spec's table, the fields of serverInfo,
// advertise and status, and every kind of bad client text turned into a
// BadRequest rather than an exception. Also the --live address parser.
#include "rig/live/ws_protocol.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rig/live/live_server.hpp"

namespace {

using namespace rig::live;
using nlohmann::json;

std::vector<unsigned> unsigned_bytes(const std::string& s) {
  std::vector<unsigned> out;
  for (const char c : s) out.push_back(static_cast<unsigned char>(c));
  return out;
}

// Spec, "Message Data": 1 byte opcode 0x01, 4 bytes uint32 subscription id,
// 8 bytes uint64 receive timestamp [ns], the payload; integers little-endian.
TEST(MessageDataFrame, HasTheSpecsByteLayout) {
  const std::string frame = message_data_frame(0x04030201u, 0x0807060504030201ull, "{\"a\":1}");
  const std::vector<unsigned> expected = {0x01,                    // opcode
                                          0x01, 0x02, 0x03, 0x04,  // subscription id, LE
                                          0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08,  // t, LE
                                          '{',  '"',  'a',  '"',  ':',  '1',  '}'};
  EXPECT_EQ(unsigned_bytes(frame), expected);
  EXPECT_EQ(kMessageDataHeaderBytes, 13u);
}

TEST(MessageDataFrame, CarriesLargeValuesAndAnEmptyPayload) {
  const std::string frame = message_data_frame(0xFFFFFFFFu, 15'000'000'000ull, "");
  ASSERT_EQ(frame.size(), 13u);
  std::uint32_t id = 0;
  std::uint64_t t = 0;
  for (int i = 3; i >= 0; --i) id = (id << 8) | static_cast<unsigned char>(frame[1 + i]);
  for (int i = 7; i >= 0; --i) t = (t << 8) | static_cast<unsigned char>(frame[5 + i]);
  EXPECT_EQ(id, 0xFFFFFFFFu);
  EXPECT_EQ(t, 15'000'000'000ull);
}

TEST(ServerMessages, ServerInfoHasTheSpecsFields) {
  const json j = json::parse(server_info_json("hilrig rig", "42"));
  EXPECT_EQ(j["op"], "serverInfo");
  EXPECT_EQ(j["name"], "hilrig rig");
  EXPECT_EQ(j["capabilities"], json::array());
  EXPECT_EQ(j["supportedEncodings"], json::array());
  EXPECT_EQ(j["metadata"], json::object());
  EXPECT_EQ(j["sessionId"], "42");
}

TEST(ServerMessages, ServerInfoWithServicesOffersTheCapabilityAndJson) {
  const json j = json::parse(server_info_json("hilrig rig", "42", true));
  EXPECT_EQ(j["capabilities"], json::array({"services"}));
  EXPECT_EQ(j["supportedEncodings"], json::array({"json"}));
}

// Spec, "Service Call Response": opcode 0x03, uint32 LE service id, uint32 LE
// call id, uint32 LE encoding length, the encoding, the payload.
TEST(ServiceMessages, ResponseHasTheSpecsByteLayout) {
  const std::string frame = service_call_response_frame(0x04030201u, 0x08070605u, "json", "{}");
  const std::vector<unsigned> expected = {0x03,                    // opcode
                                          0x01, 0x02, 0x03, 0x04,  // service id, LE
                                          0x05, 0x06, 0x07, 0x08,  // call id, LE
                                          0x04, 0x00, 0x00, 0x00,  // encoding length, LE
                                          'j',  's',  'o',  'n',  '{', '}'};
  EXPECT_EQ(unsigned_bytes(frame), expected);
}

// Spec, "Service Call Request": the same layout with opcode 0x02.
TEST(ServiceMessages, ParsesARequestLaidOutAsTheSpecSays) {
  const std::string bytes("\x02\x0a\x00\x00\x00\xff\xff\xff\xff\x04\x00\x00\x00json{\"a\":1}", 24);
  const auto parsed = parse_client_binary(bytes);
  ASSERT_TRUE(std::holds_alternative<ServiceCallRequest>(parsed));
  const auto& r = std::get<ServiceCallRequest>(parsed);
  EXPECT_EQ(r.service_id, 10u);
  EXPECT_EQ(r.call_id, 0xFFFFFFFFu);
  EXPECT_EQ(r.encoding, "json");
  EXPECT_EQ(r.payload, R"({"a":1})");
}

TEST(ServiceMessages, RefusesEveryMalformedBinaryMessage) {
  for (const std::string& bad :
       {std::string(), std::string("\x01\x00\x00\x00\x00{}", 7),
        std::string("\x02\x01\x00\x00\x00", 5),
        std::string("\x02\x01\x00\x00\x00\x01\x00\x00\x00\x05\x00\x00\x00js", 15),
        std::string("\x02\x01\x00\x00\x00\x01\x00\x00\x00\xff\xff\xff\xff", 13)}) {
    const auto parsed = parse_client_binary(bad);
    ASSERT_TRUE(std::holds_alternative<BadRequest>(parsed)) << bad.size();
    EXPECT_FALSE(std::get<BadRequest>(parsed).why.empty());
  }
}

TEST(ServiceMessages, AdvertisesAndFailsWithTheSpecsFields) {
  const json a = json::parse(advertise_services_json(
      {{3, "rig.inject_fault", "hilrig/InjectFault", R"({"type":"object"})", R"({"x":1})"}}));
  EXPECT_EQ(a["op"], "advertiseServices");
  const json& s = a["services"][0];
  EXPECT_EQ(s["id"], 3);
  EXPECT_EQ(s["name"], "rig.inject_fault");
  EXPECT_EQ(s["type"], "hilrig/InjectFault");
  EXPECT_EQ(s["request"]["encoding"], "json");
  EXPECT_EQ(s["request"]["schemaEncoding"], "jsonschema");
  EXPECT_EQ(s["request"]["schema"], R"({"type":"object"})");
  EXPECT_EQ(s["response"]["schema"], R"({"x":1})");
  EXPECT_EQ(s["requestSchema"], R"({"type":"object"})");  // the older fields, for older clients
  const json f = json::parse(service_call_failure_json(3, 9, "no such kind"));
  EXPECT_EQ(f, json({{"op", "serviceCallFailure"},
                     {"serviceId", 3},
                     {"callId", 9},
                     {"message", "no such kind"}}));
}

TEST(ServerMessages, AdvertiseListsJsonChannelsWithTheirJsonSchemas) {
  const json j =
      json::parse(advertise_json({{1, "/truth/mav1", "rig.MavTruth", "{\"type\":\"object\"}"},
                                  {7, "/tf", "foxglove.X", "{}"}}));
  EXPECT_EQ(j["op"], "advertise");
  ASSERT_EQ(j["channels"].size(), 2u);
  const auto& c = j["channels"][0];
  EXPECT_EQ(c["id"], 1);
  EXPECT_EQ(c["topic"], "/truth/mav1");
  EXPECT_EQ(c["encoding"], "json");
  EXPECT_EQ(c["schemaName"], "rig.MavTruth");
  EXPECT_EQ(c["schema"], "{\"type\":\"object\"}");  // the schema text, as a string
  EXPECT_EQ(c["schemaEncoding"], "jsonschema");
  EXPECT_EQ(j["channels"][1]["id"], 7);
}

TEST(ServerMessages, StatusHasLevelAndMessageAndSurvivesBytesThatAreNotUtf8) {
  const json j = json::parse(status_json(StatusLevel::error, "bad"));
  EXPECT_EQ(j["op"], "status");
  EXPECT_EQ(j["level"], 2);  // 0 info, 1 warning, 2 error
  EXPECT_EQ(j["message"], "bad");
  EXPECT_EQ(json::parse(status_json(StatusLevel::warning, "x"))["level"], 1);
  EXPECT_NO_THROW(json::parse(status_json(StatusLevel::error, "op '\xff\xfe'")));
}

TEST(ClientText, SubscribeAndUnsubscribeAsTheSpecsExamples) {
  const auto s = parse_client_text(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":5}]})");
  ASSERT_TRUE(std::holds_alternative<SubscribeRequest>(s));
  const auto& subs = std::get<SubscribeRequest>(s).subscriptions;
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(subs[0].id, 0u);
  EXPECT_EQ(subs[0].channel_id, 3u);
  EXPECT_EQ(subs[1].id, 1u);
  EXPECT_EQ(subs[1].channel_id, 5u);
  const auto u = parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[0,1]})");
  ASSERT_TRUE(std::holds_alternative<UnsubscribeRequest>(u));
  EXPECT_EQ(std::get<UnsubscribeRequest>(u).subscription_ids, (std::vector<std::uint32_t>{0, 1}));
}

TEST(ClientText, AcceptsWholeNumbersWrittenAsDoubles) {
  // A JavaScript client's numbers are doubles; 3.0 is the whole number 3.
  const auto s =
      parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":2.0,"channelId":3.0}]})");
  ASSERT_TRUE(std::holds_alternative<SubscribeRequest>(s));
  EXPECT_EQ(std::get<SubscribeRequest>(s).subscriptions.at(0).channel_id, 3u);
}

TEST(ClientText, EveryBadMessageIsABadRequestNeverAnException) {
  const std::vector<std::string> bad = {
      "",
      "not json",
      "{\"op\":",
      "[1,2]",
      "42",
      "{}",
      R"({"op":7})",
      R"({"op":"fetchAsset","uri":"x","requestId":1})",
      R"({"op":"advertise","channels":[]})",  // clientPublish is not offered
      R"({"op":"subscribe"})",
      R"({"op":"subscribe","subscriptions":{}})",
      R"({"op":"subscribe","subscriptions":[1]})",
      R"({"op":"subscribe","subscriptions":[{"id":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":"1","channelId":1}]})",
      R"({"op":"unsubscribe"})",
      R"({"op":"unsubscribe","subscriptionIds":["a"]})",
      R"({"op":"unsubscribe","subscriptionIds":[1e300]})",
      "{\"op\":\"\xff\"}",
  };
  for (const auto& text : bad) {
    ClientRequest r;
    ASSERT_NO_THROW(r = parse_client_text(text)) << text;
    ASSERT_TRUE(std::holds_alternative<BadRequest>(r)) << text;
    EXPECT_FALSE(std::get<BadRequest>(r).why.empty()) << text;
  }
}

TEST(ListenAddress, ParsesHostPortForms) {
  auto a = parse_listen_address("127.0.0.1:8765");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 8765);
  a = parse_listen_address(":0");
  EXPECT_EQ(a.host, "127.0.0.1");  // loopback unless another address is given
  EXPECT_EQ(a.port, 0);
  a = parse_listen_address("9000");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 9000);
  a = parse_listen_address("0.0.0.0:8765");
  EXPECT_EQ(a.host, "0.0.0.0");
  a = parse_listen_address("[::1]:8765");
  EXPECT_EQ(a.host, "::1");
  EXPECT_EQ(a.port, 8765);
}

TEST(ListenAddress, RefusesWhatIsNotAnAddressSayingWhatWasExpected) {
  for (const char* text : {"", "localhost:8765", "127.0.0.1:", "127.0.0.1:65536", "1.2.3.4:x",
                           "[::1]8765", "127.0.0.1:80:80"}) {
    try {
      (void)parse_listen_address(text);
      ADD_FAILURE() << "accepted '" << text << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("expected HOST:PORT"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
