// Golden byte vectors for the DJI OPEN codec, anchored outside the codec.
//
// The rig's N1 emulator and the autonomy's driver share messages.cpp, so an
// error there round-trips unnoticed. Here every byte is written out from DJI's
// published layouts (little-endian, packed, as DJI's own headers declare them
// under #pragma pack(1)), and every CRC is checked with a bit-by-bit CRC
// written in this file from the published polynomials and seed, not with
// crc.cpp. Each vector asserts (a) our encoder produces exactly these bytes and
// (b) our decoder recovers the field values.
//
// Sources (facts only: field order, types, sizes, ids, bit meanings, codes):
//  [open]   developer.dji.com/onboard-sdk/documentation/protocol-doc/open-protocol.html
//           (2016-06-24): frame header fields and bit widths.
//  [vrc]    developer.dji.com/onboard-sdk/documentation/Protocol-Documents/
//           virtual-rc-protocol.html (2016-06-24): 05:00 enable/disable, 05:01 channel data.
//  [type]   dji-sdk/Onboard-SDK osdk-core dji_type.hpp (3.x): OpenHeader bit fields,
//           ActivateData, VirtualRCSetting, VirtualRCData.
//  [proto]  osdk-core/protocol dji_open_protocol.hpp/.cpp (3.3): crc_tab16, crc_tab32,
//           CRC_INIT 0x3AA3, crc update, calculateLength and padding, header checks.
//  [cmd]    osdk-core/api dji_command.hpp/.cpp (3.3): command sets and ids.
//  [err]    osdk-core/api/src/dji_error.cpp (3.3): ACK codes.
//  [api31]  DJI_API.h of Onboard-SDK 3.1 (docs.ros.org dji_sdk_lib): ACK_ERROR_CODE,
//           TASK_ACK_CODE, VIRTUALRC_CODE.
//  [tel]    osdk-core/api/inc/dji_telemetry.hpp (3.3): Quaternion, Vector3f,
//           LegacyTimeStamp, LegacyVelocity, GlobalPosition, Mag, RC, Gimbal, SDKInfo,
//           LegacyStatus, LegacyBattery.
//  [bc]     osdk-core/api dji_broadcast.hpp/.cpp (3.3): FLAG_* / FLAG_M100_* bits,
//           unpackM100Data order, FREQ_* codes, setFreqDefaultsM100_31.
//  [ctl]    osdk-core/api/inc/dji_control.hpp (3.3): CtrlData, flag bit enums,
//           LegacyCMD, LegacyCMDData.
//  [veh]    osdk-core/api/src/dji_vehicle.cpp (3.3): parseDroneVersionInfo, activate.
//  [spec]   shared/spec/dji-open-protocol.md: CRC check values, M100 name string.
//  [aesavs] NIST AESAVS, ECBVarTxt256 count 0: key 0, plaintext 80 00..00,
//           ciphertext dd c6 bf 79 0c 15 76 0d 8d 9a eb 6f 9a 75 fd 4e.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "firmware_bridge/dji/aes.hpp"
#include "firmware_bridge/dji/crc.hpp"
#include "firmware_bridge/dji/frame.hpp"
#include "firmware_bridge/dji/messages.hpp"
#include "firmware_bridge/dji/parser.hpp"

namespace firmware_bridge::dji {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes vec(std::span<const std::uint8_t> s) {
  return {s.begin(), s.end()};
}

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// ---- reference CRCs ----------------------------------------------------------------
// [proto]: both CRCs are reflected, shift right, seeded with CRC_INIT 0x3AA3 (the
// CRC32 seed is that uint16 widened, 0x00003AA3), no final XOR. Written bit by
// bit from the reflected polynomials, with no table and nothing from crc.cpp.

std::uint16_t ref_crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0x3AA3) {
  for (const std::uint8_t b : bytes) {
    crc ^= b;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 1U) ? static_cast<std::uint16_t>((crc >> 1) ^ 0xA001U)
                       : static_cast<std::uint16_t>(crc >> 1);
    }
  }
  return crc;
}

std::uint32_t ref_crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0x00003AA3U) {
  for (const std::uint8_t b : bytes) {
    crc ^= b;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 1U) ? (crc >> 1) ^ 0xEDB88320U : crc >> 1;
  }
  return crc;
}

// Checks a frame's CRC fields against the reference CRCs: CRC16 (LE) at bytes
// 10-11 over bytes 0-9, CRC32 (LE) in the last four bytes over all before.
void expect_reference_crcs(const Bytes& f) {
  ASSERT_GE(f.size(), 16U);
  const std::uint16_t h = ref_crc16(std::span(f).first(10));
  EXPECT_EQ(f[10], h & 0xFFU);
  EXPECT_EQ(f[11], h >> 8);
  const std::uint32_t t = ref_crc32(std::span(f).first(f.size() - 4));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f[f.size() - 4 + i], (t >> (8 * i)) & 0xFFU) << i;
}

// One frame out of the parser (copied out of the callback).
struct Parsed {
  FrameHeader header;
  Bytes data;
};

Parsed parse_one(const Bytes& wire, const AesEcb* cipher = nullptr) {
  FrameParser parser;
  parser.set_cipher(cipher);
  std::vector<Parsed> got;
  parser.feed(wire, [&](const FrameView& v) { got.push_back({v.header, vec(v.data)}); });
  EXPECT_EQ(got.size(), 1U);
  EXPECT_EQ(parser.counters().rejected_frames(), 0U);
  return got.empty() ? Parsed{} : got.front();
}

// Encodes `m` and decodes `golden` both ways: by type and by set/id.
template <typename M>
void expect_command_payload(const M& m, const Bytes& golden) {
  EXPECT_EQ(vec(encode_payload(m).view()), golden);
  const auto typed = M::decode(golden);
  ASSERT_TRUE(typed);
  EXPECT_EQ(*typed, m);
  const auto any = decode_message(M::kSet, M::kId, golden);
  ASSERT_TRUE(any);
  ASSERT_TRUE(std::holds_alternative<M>(*any));
  EXPECT_EQ(std::get<M>(*any), m);
}

// ---- CRCs and the frame header -------------------------------------------------------

TEST(DjiGolden, ReferenceCrcsReproduceDjisPublishedTables) {
  // [proto] crc_tab16 / crc_tab32: entry i is byte i run through a zero register.
  const std::array<std::pair<std::uint8_t, std::uint16_t>, 5> t16{
      {{1, 0xC0C1}, {2, 0xC181}, {3, 0x0140}, {128, 0xA001}, {255, 0x4040}}};
  for (const auto& [i, v] : t16) EXPECT_EQ(ref_crc16(Bytes{i}, 0), v) << int{i};
  const std::array<std::pair<std::uint8_t, std::uint32_t>, 5> t32{{{1, 0x77073096U},
                                                                   {2, 0xEE0E612CU},
                                                                   {3, 0x990951BAU},
                                                                   {128, 0xEDB88320U},
                                                                   {255, 0x2D02EF8DU}}};
  for (const auto& [i, v] : t32) EXPECT_EQ(ref_crc32(Bytes{i}, 0), v) << int{i};
  // [spec] check values over ASCII "123456789" with the 0x3AA3 seed.
  const Bytes check{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(ref_crc16(check), 0x2752);
  EXPECT_EQ(ref_crc32(check), 0xE4D9DC14U);
  // Our table-driven (slicing-by-8) CRCs agree with the reference.
  EXPECT_EQ(crc16(check), ref_crc16(check));
  EXPECT_EQ(crc32(check), ref_crc32(check));
  Bytes ramp(1000);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<std::uint8_t>(i * 37 + 11);
  EXPECT_EQ(crc16(ramp), ref_crc16(ramp));
  EXPECT_EQ(crc32(ramp), ref_crc32(ramp));
}

TEST(DjiGolden, HeaderBitFieldsAreDjisOpenHeader) {
  // [open]/[type] OpenHeader, LSB first: sof:8 | length:10 version:6 | sessionID:5
  // isAck:1 reserved0:2 | padding:5 enc:3 | reserved1:24 | sequenceNumber:16 | crc:16.
  // LEN 0x123 = 291 (12 header + 275 data + 4 CRC32), session 31, ACK, SEQ 0xBEEF.
  const Bytes data(275, 0x5A);
  const auto f = make_frame(FrameHeader{31, true, Encryption::none, 0xBEEF}, data);
  const Bytes head{0xAA,              // SOF
                   0x23, 0x01,        // LEN bits 0-9 = 0x123, VER bits 10-15 = 0
                   0x3F,              // SESSION 31 | ACK (bit 5) | RES0 = 0
                   0x00,              // PADDING 0 | ENC 0
                   0x00, 0x00, 0x00,  // RES1
                   0xEF, 0xBE};       // SEQ
  ASSERT_EQ(f.size, 291U);
  EXPECT_EQ(vec(f.view().first(10)), head);
  expect_reference_crcs(vec(f.view()));
}

// 01:03 movement control on session 0, SEQ 0x1234: the whole frame by hand.
// [ctl] CtrlData {u8 flag; float32 x, y, z, yaw}, flag 0x48 = HORIZONTAL_VELOCITY 0x40 |
// VERTICAL_VELOCITY 0x00 | YAW_RATE 0x08 | HORIZONTAL_GROUND 0x00 | STABLE_DISABLE;
// x 1.0 (3F800000), y -2.5 (C0200000), z 0.5 (3F000000), yaw 10.0 (41200000).
// LEN = 12 + 2 + 17 + 4 = 35 ([proto] calculateLength, no encryption).
const Bytes kMovementFrame{0xAA, 0x23, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // SOF LEN S0 ...
                           0x34, 0x12,                                      // SEQ
                           0xE1, 0x72,                                      // CRC16
                           0x01, 0x03,                                      // set, id
                           0x48,                                            // flag
                           0x00, 0x00, 0x80, 0x3F,                          // x
                           0x00, 0x00, 0x20, 0xC0,                          // y
                           0x00, 0x00, 0x00, 0x3F,                          // z
                           0x00, 0x00, 0x20, 0x41,                          // yaw
                           0xB7, 0x46, 0xFE, 0x27};                         // CRC32

TEST(DjiGolden, MovementControlFrame) {
  expect_reference_crcs(kMovementFrame);
  MovementControl m;
  m.mode = MovementMode{HorizontalMode::velocity_m_s, VerticalMode::velocity_m_s,
                        YawMode::rate_deg_s, HorizontalFrame::ground, false};
  m.x = 1.0F;
  m.y = -2.5F;
  m.z = 0.5F;
  m.yaw = 10.0F;
  EXPECT_EQ(vec(make_message(FrameHeader{0, false, Encryption::none, 0x1234}, m).view()),
            kMovementFrame);
  const Parsed p = parse_one(kMovementFrame);
  EXPECT_EQ(p.header, (FrameHeader{0, false, Encryption::none, 0x1234}));
  const auto msg = decode_message(p.data[0], p.data[1], std::span(p.data).subspan(2));
  ASSERT_TRUE(msg);
  ASSERT_TRUE(std::holds_alternative<MovementControl>(*msg));
  const auto& got = std::get<MovementControl>(*msg);
  EXPECT_EQ(got.mode.to_byte(), 0x48);
  EXPECT_EQ(got.x, 1.0F);
  EXPECT_EQ(got.y, -2.5F);
  EXPECT_EQ(got.z, 0.5F);
  EXPECT_EQ(got.yaw, 10.0F);
}

// 01:01 task, take off, on session 3 with SEQ 0x00FF. [ctl] LegacyCMDData {u8
// sequence, u8 cmd}, LegacyCMD takeOff = 4.
const Bytes kTaskFrame{0xAA, 0x14, 0x00, 0x03, 0x00, 0x00,
                       0x00, 0x00, 0xFF, 0x00, 0x77, 0x7E,  // CRC16
                       0x01, 0x01, 0x01, 0x04,              // set, id, sequence 1, take off
                       0xC0, 0xD9, 0x81, 0xD4};             // CRC32

TEST(DjiGolden, TaskFrame) {
  expect_reference_crcs(kTaskFrame);
  EXPECT_EQ(vec(make_message(FrameHeader{3, false, Encryption::none, 0x00FF},
                             TaskRequest{1, TaskCommand::take_off})
                    .view()),
            kTaskFrame);
  const Parsed p = parse_one(kTaskFrame);
  EXPECT_EQ(p.header, (FrameHeader{3, false, Encryption::none, 0x00FF}));
  const auto msg = decode_message(p.data[0], p.data[1], std::span(p.data).subspan(2));
  ASSERT_TRUE(msg);
  EXPECT_EQ(std::get<TaskRequest>(*msg), (TaskRequest{1, TaskCommand::take_off}));
}

// The activation ACK, code 0 (success), answering session 2 / SEQ 7: ACK flag
// set, session and SEQ echoed, data = the u16 code only (no set/id) [open].
const Bytes kActivationAckFrame{0xAA, 0x12, 0x00, 0x22, 0x00, 0x00,
                                0x00, 0x00, 0x07, 0x00, 0x2E, 0x1C,  // CRC16
                                0x00, 0x00,                          // ActivationACK::SUCCESS
                                0x6F, 0xE3, 0x0F, 0xD1};             // CRC32

TEST(DjiGolden, ActivationAckFrame) {
  expect_reference_crcs(kActivationAckFrame);
  EXPECT_EQ(vec(make_ack_code(FrameHeader{2, false, Encryption::none, 7},
                              static_cast<std::uint16_t>(ActivationResult::success))
                    .view()),
            kActivationAckFrame);
  const Parsed p = parse_one(kActivationAckFrame);
  EXPECT_EQ(p.header, (FrameHeader{2, true, Encryption::none, 7}));
  const auto ack = AckCode::decode(p.data);
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->code, 0);
}

// ---- commands ----------------------------------------------------------------------

TEST(DjiGolden, CommandSetsAndIdsAreDjis) {
  // [cmd] CMDSet activation 0x00 {getVersion 0x00, activate 0x01, frequency 0x10,
  // toMobile 0xFE}, control 0x01 {setControl 0x00, task 0x01, control 0x03, setArm
  // 0x05}, broadcast 0x02 {broadcast 0x00, lostCTRL 0x01}, virtualRC 0x05 {settings,
  // data: both defined with the set only, so id 0x00 in 3.3+}.
  using P = std::pair<std::uint8_t, std::uint8_t>;
  EXPECT_EQ(P(VersionQuery::kSet, VersionQuery::kId), P(0x00, 0x00));
  EXPECT_EQ(P(ActivateRequest::kSet, ActivateRequest::kId), P(0x00, 0x01));
  EXPECT_EQ(P(BroadcastFrequency::kSet, BroadcastFrequency::kId), P(0x00, 0x10));
  EXPECT_EQ(P(DataToMobile::kSet, DataToMobile::kId), P(0x00, 0xFE));
  EXPECT_EQ(P(ControlAuthorityRequest::kSet, ControlAuthorityRequest::kId), P(0x01, 0x00));
  EXPECT_EQ(P(TaskRequest::kSet, TaskRequest::kId), P(0x01, 0x01));
  EXPECT_EQ(P(MovementControl::kSet, MovementControl::kId), P(0x01, 0x03));
  EXPECT_EQ(P(ArmRequest::kSet, ArmRequest::kId), P(0x01, 0x05));
  EXPECT_EQ(P(FlightData::kSet, FlightData::kId), P(0x02, 0x00));
  EXPECT_EQ(P(LostAuthority::kSet, LostAuthority::kId), P(0x02, 0x01));
  EXPECT_EQ(P(VirtualRcSettings::kSet, VirtualRcSettings::kId), P(0x05, 0x00));
  EXPECT_EQ(P(VirtualRcData::kSet, VirtualRcData::kId), P(0x05, 0x00));
}

TEST(DjiGolden, VersionQueryPayload) {
  // [veh] getDroneVersion sends one byte, cmd_data = 0.
  expect_command_payload(VersionQuery{}, Bytes{0x00});
}

TEST(DjiGolden, ActivatePayload) {
  // [type] ActivateData {u32 ID; u32 reserved; u32 version; u8 iosID[32]} (encKey
  // pointer not sent: sizeof - sizeof(char*) = 44). [veh] reserved = 2, version =
  // the firmware read from the version reply, iosID = 32 x '0'.
  const Bytes golden = cat({{0x39, 0x30, 0x00, 0x00},  // ID 12345
                            {0x02, 0x00, 0x00, 0x00},  // reserved (API level) 2
                            {0x00, 0x0A, 0x01, 0x03},  // version 0x03010A00 (3.1.10.0)
                            Bytes(32, '0')});          // iosID
  ActivateRequest a;
  a.app_id = 12345;
  a.api_level = 2;
  a.firmware_version = firmware_version(3, 1, 10, 0);
  a.bundle_id.fill('0');
  expect_command_payload(a, golden);
  EXPECT_EQ(ActivateRequest::decode(golden)->firmware_version, 0x03010A00U);
}

TEST(DjiGolden, BroadcastFrequencyPayload) {
  // [bc] 16 bytes, one FREQ code per item; FREQ_0HZ 0, 1HZ 1, 10HZ 2, 50HZ 3,
  // 100HZ 4, HOLD 5. Values: setFreqDefaultsM100_31 for items 0-11, rest 0.
  const Bytes golden{1, 2, 3, 4, 3, 2, 1, 2, 3, 4, 3, 2, 0, 0, 0, 0};
  BroadcastFrequency f;
  const std::array<FrequencyCode, 12> m100{
      FrequencyCode::hz1,  FrequencyCode::hz10,  FrequencyCode::hz50, FrequencyCode::hz100,
      FrequencyCode::hz50, FrequencyCode::hz10,  FrequencyCode::hz1,  FrequencyCode::hz10,
      FrequencyCode::hz50, FrequencyCode::hz100, FrequencyCode::hz50, FrequencyCode::hz10};
  for (std::size_t i = 0; i < m100.size(); ++i) f.codes[i] = static_cast<std::uint8_t>(m100[i]);
  expect_command_payload(f, golden);
  EXPECT_EQ(static_cast<int>(FrequencyCode::keep), 5);
  EXPECT_EQ(frequency_hz(FrequencyCode::hz100), 100U);
}

TEST(DjiGolden, DataToMobilePayload) {
  // Raw bytes, no framing of their own.
  DataToMobile d;
  const Bytes golden{'h', 'i', 'l', 0x00, 0xFF};
  std::copy(golden.begin(), golden.end(), d.bytes.begin());
  d.size = golden.size();
  expect_command_payload(d, golden);
}

TEST(DjiGolden, ControlAuthorityPayloads) {
  // One byte: 1 obtain, 0 release.
  expect_command_payload(ControlAuthorityRequest{true}, Bytes{0x01});
  expect_command_payload(ControlAuthorityRequest{false}, Bytes{0x00});
}

TEST(DjiGolden, TaskPayloads) {
  // [ctl] LegacyCMDData {u8 sequence; u8 cmd}; LegacyCMD goHome 1, takeOff 4, landing 6.
  expect_command_payload(TaskRequest{1, TaskCommand::take_off}, Bytes{0x01, 0x04});
  expect_command_payload(TaskRequest{2, TaskCommand::land}, Bytes{0x02, 0x06});
  expect_command_payload(TaskRequest{200, TaskCommand::go_home}, Bytes{0xC8, 0x01});
}

TEST(DjiGolden, MovementModeBitsAreDjis) {
  // [ctl] bits 7:6 HorizontalLogic (ANGLE 0x00, VELOCITY 0x40, POSITION 0x80), bits
  // 5:4 VerticalLogic (VELOCITY 0x00, POSITION 0x10, THRUST 0x20), bit 3 YawLogic
  // (ANGLE 0x00, RATE 0x08), bits 2:1 HorizontalCoordinate (GROUND 0x00, BODY 0x02),
  // bit 0 StableMode (ENABLE 0x01).
  struct Case {
    std::uint8_t byte;
    MovementMode mode;
  };
  const std::array<Case, 5> cases{{
      {0x80 | 0x10 | 0x00 | 0x00 | 0x01,
       {HorizontalMode::position_offset_m, VerticalMode::height_m, YawMode::angle_deg,
        HorizontalFrame::ground, true}},
      {0x40 | 0x00 | 0x08 | 0x00,
       {HorizontalMode::velocity_m_s, VerticalMode::velocity_m_s, YawMode::rate_deg_s,
        HorizontalFrame::ground, false}},
      {0x00 | 0x10 | 0x00 | 0x02,
       {HorizontalMode::angle_deg, VerticalMode::height_m, YawMode::angle_deg,
        HorizontalFrame::body, false}},
      {0x00 | 0x20 | 0x08 | 0x02,
       {HorizontalMode::angle_deg, VerticalMode::thrust_pct, YawMode::rate_deg_s,
        HorizontalFrame::body, false}},
      {0x40 | 0x00 | 0x08 | 0x02 | 0x01,
       {HorizontalMode::velocity_m_s, VerticalMode::velocity_m_s, YawMode::rate_deg_s,
        HorizontalFrame::body, true}},
  }};
  for (const auto& c : cases) {
    EXPECT_EQ(c.mode.to_byte(), c.byte);
    EXPECT_EQ(MovementMode::from_byte(c.byte), c.mode) << int{c.byte};
  }
}

TEST(DjiGolden, MovementControlPayload) {
  // [ctl] CtrlData, 17 bytes: flag 0x91 (POSITION | VERTICAL_POSITION | YAW_ANGLE |
  // GROUND | STABLE), x -1.0 (BF800000), y 0.25 (3E800000), z 3.0 (40400000),
  // yaw -90.0 (C2B40000).
  const Bytes golden{0x91, 0x00, 0x00, 0x80, 0xBF, 0x00, 0x00, 0x80, 0x3E,
                     0x00, 0x00, 0x40, 0x40, 0x00, 0x00, 0xB4, 0xC2};
  MovementControl m;
  m.mode = *MovementMode::from_byte(0x91);
  m.x = -1.0F;
  m.y = 0.25F;
  m.z = 3.0F;
  m.yaw = -90.0F;
  expect_command_payload(m, golden);
}

TEST(DjiGolden, ArmPayloads) {
  // One byte: 1 arm, 0 disarm.
  expect_command_payload(ArmRequest{true}, Bytes{0x01});
  expect_command_payload(ArmRequest{false}, Bytes{0x00});
}

TEST(DjiGolden, VirtualRcSettingsPayloads) {
  // [type]/[vrc] VirtualRCSetting {u8 enable:1; u8 cutoff:1; u8 reserved:6}; cutoff 1 =
  // CutOff_ToRealRC (back to the real RC when virtual RC stops), 0 = RC-lost logic.
  expect_command_payload(VirtualRcSettings{true, true}, Bytes{0x03});
  expect_command_payload(VirtualRcSettings{true, false}, Bytes{0x01});
  expect_command_payload(VirtualRcSettings{false, true}, Bytes{0x02});
  expect_command_payload(VirtualRcSettings{false, false}, Bytes{0x00});
}

TEST(DjiGolden, VirtualRcDataPayload) {
  // [type]/[vrc] VirtualRCData: 16 x u32, default mapping roll, pitch, throttle, yaw,
  // gear, reserved, mode, Channel_07..15; 1024 neutral, +-660.
  const std::array<std::uint32_t, 16> ch{1684, 364,  1024, 1354, 1324, 1024, 1552, 1024,
                                         1024, 1024, 1024, 1024, 1024, 1024, 1024, 1024};
  const Bytes golden = cat({{0x94, 0x06, 0x00, 0x00},    // roll 1684
                            {0x6C, 0x01, 0x00, 0x00},    // pitch 364
                            {0x00, 0x04, 0x00, 0x00},    // throttle 1024
                            {0x4A, 0x05, 0x00, 0x00},    // yaw 1354
                            {0x2C, 0x05, 0x00, 0x00},    // gear 1324
                            {0x00, 0x04, 0x00, 0x00},    // reserved 1024
                            {0x10, 0x06, 0x00, 0x00}});  // mode 1552
  Bytes full = golden;
  for (int i = 7; i < 16; ++i) full.insert(full.end(), {0x00, 0x04, 0x00, 0x00});
  VirtualRcData d;
  d.channels = ch;
  expect_command_payload(d, full);
}

TEST(DjiGolden, VirtualRcDataAtDjisDocumentedId) {
  // [vrc] lists channel data as CMD ID 0x01, and SDK 3.1 sends it there ([api31]
  // VIRTUALRC_CODE: SETTINGS 0, DATA 1); SDK 3.3+ sends it as 05:00 ([cmd]). The N1
  // must take both; 05:01 carries only the 64-byte data.
  Bytes data;
  for (int i = 0; i < 16; ++i) data.insert(data.end(), {0x00, 0x04, 0x00, 0x00});
  const auto msg = decode_message(0x05, 0x01, data);
  ASSERT_TRUE(msg);
  ASSERT_TRUE(std::holds_alternative<VirtualRcData>(*msg));
  for (const auto c : std::get<VirtualRcData>(*msg).channels) EXPECT_EQ(c, 1024U);
  EXPECT_FALSE(decode_message(0x05, 0x01, Bytes{0x03})) << "settings are 05:00 only";
  EXPECT_FALSE(decode_message(0x05, 0x02, data));
}

// ---- ACKs --------------------------------------------------------------------------

TEST(DjiGolden, AckCodesAreDjis) {
  // [err] ActivationACK 0-8; [api31] ACK_ERROR_CODE (frequency) 0/1; [err]
  // ControlACK::SetControl 0x00-0x04, 0x06; LegacyTask SUCCESS 0x0002 FAIL 0x0001;
  // SetArm 0-3; CommonACK NO_AUTHORIZATION_ERROR 0xFF01 (version: not activated).
  struct Code {
    std::uint16_t ours, djis;
  };
  const auto u = [](auto e) { return static_cast<std::uint16_t>(e); };
  const std::vector<Code> codes{
      {u(ActivationResult::success), 0x0000},
      {u(ActivationResult::parameter_error), 0x0001},
      {u(ActivationResult::encode_error), 0x0002},
      {u(ActivationResult::new_device), 0x0003},
      {u(ActivationResult::dji_go_not_connected), 0x0004},
      {u(ActivationResult::no_internet), 0x0005},
      {u(ActivationResult::server_refused), 0x0006},
      {u(ActivationResult::access_level_error), 0x0007},
      {u(ActivationResult::sdk_version_error), 0x0008},
      {u(FrequencyAck::ok), 0x0000},
      {u(FrequencyAck::parameter_error), 0x0001},
      {u(ControlAuthorityAck::rc_not_in_f_mode), 0x0000},
      {u(ControlAuthorityAck::released), 0x0001},
      {u(ControlAuthorityAck::obtained), 0x0002},
      {u(ControlAuthorityAck::obtain_in_progress), 0x0003},
      {u(ControlAuthorityAck::release_in_progress), 0x0004},
      {u(ControlAuthorityAck::needs_f_mode), 0x0006},
      {u(TaskAck::failed), 0x0001},
      {u(TaskAck::started), 0x0002},
      {u(ArmAck::ok), 0x0000},
      {u(ArmAck::needs_control), 0x0001},
      {u(ArmAck::already_in_state), 0x0002},
      {u(ArmAck::in_air), 0x0003},
      {kVersionActivated, 0x0000},
      {kVersionNotActivated, 0xFF01},
  };
  for (const auto& c : codes) {
    EXPECT_EQ(c.ours, c.djis);
    // On the wire: the ACK data is the u16, little-endian [open].
    const Bytes golden{static_cast<std::uint8_t>(c.djis & 0xFFU),
                       static_cast<std::uint8_t>(c.djis >> 8)};
    EXPECT_EQ(vec(encode_payload(AckCode{c.ours}).view()), golden);
    const auto f = make_ack_code(FrameHeader{4, false, Encryption::none, 0x0203}, c.ours);
    ASSERT_EQ(f.size, 18U);
    EXPECT_EQ(vec(f.view().subspan(12, 2)), golden);
    const auto back = AckCode::decode(golden);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->code, c.djis);
  }
}

TEST(DjiGolden, VersionReplyPayload) {
  // [veh] parseDroneVersionInfo: u16 ack; then, for firmware below 3.2, a u32 CRC
  // and the serial up to a NUL; then the 32-byte name "SDK-v1.0 BETA HW-AA.BB.CC.DD"
  // ([spec]: 10-character serial, name "SDK-v1.0 BETA M100-03.01.01.00").
  const std::string name = "SDK-v1.0 BETA M100-03.01.01.00";
  Bytes name_field(name.begin(), name.end());
  name_field.resize(32, 0x00);
  const Bytes golden = cat({{0x00, 0x00},              // version_ack 0 (activated)
                            {0x4D, 0x3C, 0x2B, 0x1A},  // version_crc 0x1A2B3C4D
                            {'N', '1', 'A', '2', 'B', '3', 'C', '4', 'D', '5', 0x00},
                            name_field});
  ASSERT_EQ(golden.size(), 49U);
  const VersionReply r{kVersionActivated, 0x1A2B3C4D, "N1A2B3C4D5", name};
  EXPECT_EQ(vec(encode_payload(r).view()), golden);
  const auto back = VersionReply::decode(golden);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, r);
  // As the SDK reads it: M100, third field times ten, so 3.1.10.0.
  const auto hw = parse_version_name(back->name);
  ASSERT_TRUE(hw);
  EXPECT_EQ(hw->hardware, "M100");
  EXPECT_EQ(hw->firmware, 0x03010A00U);
}

// ---- pushes ------------------------------------------------------------------------

// One value per broadcast item, with its bytes written out from [tel] (M100 types
// used by [bc] unpackM100Data, all #pragma pack(1)).
struct Item {
  BroadcastItem item;
  Bytes bytes;
};

FlightData golden_flight_data() {
  FlightData fd;
  fd.time = {400 * 3600 + 123, 1250000, 1};
  fd.q_ground_body = {0.5F, -0.5F, 0.5F, -0.5F};
  fd.acceleration = {0.25F, -0.125F, 9.75F};
  fd.velocity = {{1.5F, -2.0F, 0.75F}, true, 3};
  fd.angular_rate_rad_s = {0.0625F, -0.03125F, 1.25F};
  fd.position = {0.4375, 0.9140625, 112.5F, 10.25F, 5};
  fd.magnetometer = {1200, -350, -1000};
  fd.rc = {100, -200, 300, -400, 8000, -4545};
  fd.gimbal = {0.0F, -90.0F, 12.5F, 0x02};
  fd.flight_status = static_cast<std::uint8_t>(FlightStatus::in_air);
  fd.battery_pct = 87;
  fd.control_device = {0x0A, 2, true, false};
  return fd;
}

const std::array<Item, kBroadcastItems>& golden_items() {
  static const std::array<Item, kBroadcastItems> items{{
      // bit 0 LegacyTimeStamp {u32 time (1/400 s); u32 nanoTime; u8 syncFlag}
      {BroadcastItem::time, {0x7B, 0xF9, 0x15, 0x00, 0xD0, 0x12, 0x13, 0x00, 0x01}},
      // bit 1 Quaternion {float32 q0 (w), q1, q2, q3}
      {BroadcastItem::quaternion,
       {0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x00, 0xBF, 0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x00,
        0xBF}},
      // bit 2 Vector3f acceleration {x, y, z}
      {BroadcastItem::acceleration,
       {0x00, 0x00, 0x80, 0x3E, 0x00, 0x00, 0x00, 0xBE, 0x00, 0x00, 0x1C, 0x41}},
      // bit 3 LegacyVelocity {float32 x, y, z; u8 health:1, sensorID:4, reserve:3}:
      // health 1, sensor 3 -> 0x07
      {BroadcastItem::velocity,
       {0x00, 0x00, 0xC0, 0x3F, 0x00, 0x00, 0x00, 0xC0, 0x00, 0x00, 0x40, 0x3F, 0x07}},
      // bit 4 Vector3f angular rate
      {BroadcastItem::angular_rate,
       {0x00, 0x00, 0x80, 0x3D, 0x00, 0x00, 0x00, 0xBD, 0x00, 0x00, 0xA0, 0x3F}},
      // bit 5 GlobalPosition {float64 latitude, longitude (rad); float32 altitude,
      // height; u8 health}
      {BroadcastItem::position,
       {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xDC, 0x3F, 0x00, 0x00, 0x00, 0x00, 0x00,
        0x40, 0xED, 0x3F, 0x00, 0x00, 0xE1, 0x42, 0x00, 0x00, 0x24, 0x41, 0x05}},
      // bit 6 Mag {int16 x, y, z}
      {BroadcastItem::magnetometer, {0xB0, 0x04, 0xA2, 0xFE, 0x18, 0xFC}},
      // bit 7 RC {int16 roll, pitch, yaw, throttle, mode (F 8000), gear (down -4545)}
      {BroadcastItem::rc, {0x64, 0x00, 0x38, 0xFF, 0x2C, 0x01, 0x70, 0xFE, 0x40, 0x1F, 0x3F, 0xEE}},
      // bit 8 Gimbal {float32 roll, pitch, yaw (deg); u8 pitchLimit:1, rollLimit:1,
      // yawLimit:1, reserved:5}: roll limited -> 0x02
      {BroadcastItem::gimbal,
       {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xB4, 0xC2, 0x00, 0x00, 0x48, 0x41, 0x02}},
      // bit 9 LegacyStatus u8: M100FlightStatus IN_AIR_STANDBY 3
      {BroadcastItem::flight_status, {0x03}},
      // bit 10 LegacyBattery u8 percent
      {BroadcastItem::battery, {0x57}},
      // bit 11 SDKInfo {u8 controlMode; u8 deviceStatus:3 (0 rc, 1 app, 2 serial),
      // flightStatus:1 (1 = onboard SDK has control), vrcStatus:1, reserved:3}
      {BroadcastItem::control_device, {0x0A, 0x0A}},
  }};
  return items;
}

Bytes flag_bytes(std::uint16_t flag) {
  return {static_cast<std::uint8_t>(flag & 0xFFU), static_cast<std::uint8_t>(flag >> 8)};
}

TEST(DjiGolden, BroadcastFlagBitsAndItemSizesAreTheM100s) {
  // [bc] FLAG_TIME 0x0001, FLAG_QUATERNION 0x0002, FLAG_ACCELERATION 0x0004,
  // FLAG_VELOCITY 0x0008, FLAG_ANGULAR_RATE 0x0010, FLAG_POSITION 0x0020,
  // FLAG_M100_MAG 0x0040, FLAG_M100_RC 0x0080, FLAG_M100_GIMBAL 0x0100,
  // FLAG_M100_STATUS 0x0200, FLAG_M100_BATTERY 0x0400, FLAG_M100_DEVICE 0x0800;
  // unpackM100Data takes the items in exactly this order.
  const std::array<std::uint16_t, kBroadcastItems> flags{0x0001, 0x0002, 0x0004, 0x0008,
                                                         0x0010, 0x0020, 0x0040, 0x0080,
                                                         0x0100, 0x0200, 0x0400, 0x0800};
  for (std::size_t i = 0; i < kBroadcastItems; ++i) {
    const auto& it = golden_items()[i];
    EXPECT_EQ(static_cast<std::size_t>(it.item), i);
    EXPECT_EQ(item_bit(it.item), flags[i]) << i;
    // sizeof the packed [tel] struct of the item.
    EXPECT_EQ(kBroadcastItemSize[i], it.bytes.size()) << i;
  }
  EXPECT_EQ(kAllBroadcastItems, 0x0FFF);
}

TEST(DjiGolden, EachBroadcastItemAlone) {
  const FlightData all = golden_flight_data();
  for (const auto& it : golden_items()) {
    SCOPED_TRACE(static_cast<int>(it.item));
    FlightData fd = all;
    fd.flag = item_bit(it.item);
    const Bytes golden = cat({flag_bytes(fd.flag), it.bytes});
    EXPECT_EQ(vec(encode_payload(fd).view()), golden);
    const auto back = FlightData::decode(golden);
    ASSERT_TRUE(back);
    EXPECT_TRUE(back->same_items(fd));
  }
}

TEST(DjiGolden, FullBroadcastFrameInDjiOrder) {
  // All twelve items, flag 0x0FFF, concatenated in flag-bit order ([bc]
  // unpackM100Data), 2 + 122 = 124 bytes; as a push: session 0, SEQ 0x0102.
  Bytes payload = flag_bytes(0x0FFF);
  for (const auto& it : golden_items())
    payload.insert(payload.end(), it.bytes.begin(), it.bytes.end());
  ASSERT_EQ(payload.size(), 124U);
  const Bytes frame = cat({{0xAA, 0x8E, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x02, 0x01},  // LEN 142
                           {0x17, 0x88},                                                  // CRC16
                           {0x02, 0x00},                                                  // 02:00
                           payload,
                           {0xE1, 0xDF, 0x14, 0x08}});  // CRC32
  ASSERT_EQ(frame.size(), 142U);
  expect_reference_crcs(frame);

  FlightData fd = golden_flight_data();
  fd.flag = kAllBroadcastItems;
  EXPECT_EQ(vec(make_message(FrameHeader{0, false, Encryption::none, 0x0102}, fd).view()), frame);

  const Parsed p = parse_one(frame);
  EXPECT_EQ(p.header, (FrameHeader{0, false, Encryption::none, 0x0102}));
  const auto msg = decode_message(p.data[0], p.data[1], std::span(p.data).subspan(2));
  ASSERT_TRUE(msg);
  const auto& got = std::get<FlightData>(*msg);
  EXPECT_TRUE(got.same_items(fd));
  // The decoded fields, spelled out.
  EXPECT_EQ(got.time.ticks, 1440123U);
  EXPECT_EQ(got.time.ns, 1250000U);
  EXPECT_EQ(got.time.sync_flag, 1);
  EXPECT_EQ(got.q_ground_body, (QuaternionF{0.5F, -0.5F, 0.5F, -0.5F}));
  EXPECT_EQ(got.acceleration, (Vector3F{0.25F, -0.125F, 9.75F}));
  EXPECT_EQ(got.velocity.v_ground_m_s, (Vector3F{1.5F, -2.0F, 0.75F}));
  EXPECT_TRUE(got.velocity.healthy);
  EXPECT_EQ(got.velocity.sensor_id, 3);
  EXPECT_EQ(got.angular_rate_rad_s, (Vector3F{0.0625F, -0.03125F, 1.25F}));
  EXPECT_EQ(got.position.latitude_rad, 0.4375);
  EXPECT_EQ(got.position.longitude_rad, 0.9140625);
  EXPECT_EQ(got.position.altitude_m, 112.5F);
  EXPECT_EQ(got.position.height_m, 10.25F);
  EXPECT_EQ(got.position.gps_health, 5);
  EXPECT_EQ(got.magnetometer, (MagnetometerItem{1200, -350, -1000}));
  EXPECT_EQ(got.rc, (RcItem{100, -200, 300, -400, 8000, -4545}));
  EXPECT_EQ(got.gimbal, (GimbalItem{0.0F, -90.0F, 12.5F, 0x02}));
  EXPECT_EQ(got.flight_status, 3);
  EXPECT_EQ(got.battery_pct, 87);
  EXPECT_EQ(got.control_device.control_mode, 0x0A);
  EXPECT_EQ(got.control_device.device, 2);
  EXPECT_TRUE(got.control_device.onboard_authority);
  EXPECT_FALSE(got.control_device.virtual_rc);
}

TEST(DjiGolden, SparseBroadcastKeepsOnlyFlaggedItemsInOrder) {
  // Flag 0x0A21: time (bit 0), position (bit 5), flight status (bit 9), control
  // device (bit 11); absent items take no bytes ([bc] unpackOne skips them).
  const auto& it = golden_items();
  const Bytes golden = cat({{0x21, 0x0A}, it[0].bytes, it[5].bytes, it[9].bytes, it[11].bytes});
  ASSERT_EQ(golden.size(), 39U);
  FlightData fd = golden_flight_data();
  fd.flag = 0x0A21;
  EXPECT_EQ(vec(encode_payload(fd).view()), golden);
  const auto back = FlightData::decode(golden);
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->same_items(fd));
  EXPECT_EQ(back->position.gps_health, 5);
  EXPECT_EQ(back->flight_status, 3);
  EXPECT_EQ(flight_data_size(0x0A21), golden.size());
}

TEST(DjiGolden, LostAuthorityPayload) {
  // 02:01 push [cmd] lostCTRL; one byte, 0x04 on the M100 [spec].
  expect_command_payload(LostAuthority{0x04}, Bytes{0x04});
}

TEST(DjiGolden, FlightStatusValuesAreTheM100s) {
  // M100FlightStatus: ON_GROUND_STANDBY 1, TAKEOFF 2, IN_AIR_STANDBY 3, LANDING 4,
  // FINISHING_LANDING 5.
  EXPECT_EQ(static_cast<int>(FlightStatus::standby), 1);
  EXPECT_EQ(static_cast<int>(FlightStatus::taking_off), 2);
  EXPECT_EQ(static_cast<int>(FlightStatus::in_air), 3);
  EXPECT_EQ(static_cast<int>(FlightStatus::landing), 4);
  EXPECT_EQ(static_cast<int>(FlightStatus::finishing_landing), 5);
}

// ---- encryption --------------------------------------------------------------------

TEST(DjiGolden, EncryptedAckFrame) {
  // [proto] encrypt(): PADDING = 16 - (w mod 16), LEN = 12 + w + PADDING + 4, ENC 1;
  // data + padding AES-256-ECB encrypted before the CRCs, which cover ciphertext.
  // Key: 64 hex digits '0' (transformTwoByte -> 32 zero bytes). ACK payload 0x80,
  // w = 1, so PADDING 15 and the one block is 80 00..00, whose ciphertext under the
  // zero key is [aesavs] ECBVarTxt256 count 0.
  const Bytes frame{0xAA, 0x20, 0x00,              // LEN 32
                    0x22,                          // session 2 | ACK
                    0x2F,                          // PADDING 15 | ENC 1 << 5
                    0x00, 0x00, 0x00, 0x09, 0x00,  // RES1, SEQ 9
                    0x60, 0x82,                    // CRC16
                    0xDD, 0xC6, 0xBF, 0x79, 0x0C, 0x15, 0x76, 0x0D,
                    0x8D, 0x9A, 0xEB, 0x6F, 0x9A, 0x75, 0xFD, 0x4E,  // ciphertext
                    0x18, 0x31, 0xE5, 0xFD};                         // CRC32
  expect_reference_crcs(frame);
  const auto key = parse_app_key(std::string(64, '0'));
  ASSERT_TRUE(key);
  const AesEcb aes(*key);
  const Bytes payload{0x80};
  EXPECT_EQ(vec(make_ack(FrameHeader{2, false, Encryption::aes, 9}, payload, &aes).view()), frame);
  const Parsed p = parse_one(frame, &aes);
  EXPECT_EQ(p.header, (FrameHeader{2, true, Encryption::aes, 9}));
  EXPECT_EQ(p.data, payload) << "decrypted, the 15 padding bytes dropped";
}

}  // namespace
}  // namespace firmware_bridge::dji
