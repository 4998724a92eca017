#pragma once
// u-blox UBX binary protocol: the frame, its Fletcher-8 checksum and NAV-PVT.
//
// Frame:
//
//   | off | size | field                                   |
//   |-----|------|-----------------------------------------|
//   | 0   | 1    | sync 1 = 0xB5                           |
//   | 1   | 1    | sync 2 = 0x62                           |
//   | 2   | 1    | class                                   |
//   | 3   | 1    | id                                      |
//   | 4   | 2    | payload length N, little-endian         |
//   | 6   | N    | payload                                 |
//   | 6+N | 2    | CK_A, CK_B: 8-bit Fletcher over bytes 2..5+N |
//
// NAV-PVT (class 0x01, id 0x07, N = 92), all little-endian:
//
//   | off | type | field     | unit / meaning                                  |
//   |-----|------|-----------|-------------------------------------------------|
//   | 0   | U4   | iTOW      | GPS time of week [ms]                           |
//   | 4   | U2   | year      | UTC                                             |
//   | 6   | U1   | month     | 1..12                                           |
//   | 7   | U1   | day       | 1..31                                           |
//   | 8   | U1   | hour      | 0..23                                           |
//   | 9   | U1   | min       | 0..59                                           |
//   | 10  | U1   | sec       | 0..60                                           |
//   | 11  | X1   | valid     | bit0 validDate, bit1 validTime, bit2 fullyResolved |
//   | 12  | U4   | tAcc      | time accuracy [ns]                              |
//   | 16  | I4   | nano      | fraction of second [ns], may be negative        |
//   | 20  | U1   | fixType   | 0 none, 1 DR, 2 2D, 3 3D, 4 GNSS+DR, 5 time     |
//   | 21  | X1   | flags     | bit0 gnssFixOK, bit1 diffSoln                   |
//   | 22  | X1   | flags2    | bit6 confirmedDate, bit7 confirmedTime          |
//   | 23  | U1   | numSV     | satellites used                                 |
//   | 24  | I4   | lon       | [1e-7 deg]                                      |
//   | 28  | I4   | lat       | [1e-7 deg]                                      |
//   | 32  | I4   | height    | above ellipsoid [mm]                            |
//   | 36  | I4   | hMSL      | above mean sea level [mm]                       |
//   | 40  | U4   | hAcc      | [mm]                                            |
//   | 44  | U4   | vAcc      | [mm]                                            |
//   | 48  | I4   | velN      | [mm/s]                                          |
//   | 52  | I4   | velE      | [mm/s]                                          |
//   | 56  | I4   | velD      | [mm/s]                                          |
//   | 60  | I4   | gSpeed    | [mm/s]                                          |
//   | 64  | I4   | headMot   | [1e-5 deg]                                      |
//   | 68  | U4   | sAcc      | [mm/s]                                          |
//   | 72  | U4   | headAcc   | [1e-5 deg]                                      |
//   | 76  | U2   | pDOP      | [0.01]                                          |
//   | 78  | X1   | flags3    | bit0 invalidLlh                                 |
//   | 79  | U1x5 | reserved  | zero                                            |
//   | 84  | I4   | headVeh   | [1e-5 deg]                                      |
//   | 88  | I2   | magDec    | [1e-2 deg]                                      |
//   | 90  | U2   | magAcc    | [1e-2 deg]                                      |

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "firmware_bridge/gnss/fix.hpp"

namespace firmware_bridge::gnss {

inline constexpr std::uint8_t kUbxSync1 = 0xB5;
inline constexpr std::uint8_t kUbxSync2 = 0x62;
inline constexpr std::uint8_t kUbxClassNav = 0x01;
inline constexpr std::uint8_t kUbxIdNavPvt = 0x07;
inline constexpr std::size_t kUbxNavPvtLength = 92;
//! Longest payload the reader accepts; longer lengths are treated as corruption.
inline constexpr std::size_t kUbxMaxPayload = 512;

//! Fletcher-8 over `bytes` (class, id, length and payload of a frame).
std::array<std::uint8_t, 2> ubx_checksum(std::span<const std::uint8_t> bytes);
//! A whole frame around `payload`.
std::vector<std::uint8_t> ubx_frame(std::uint8_t cls, std::uint8_t id,
                                    std::span<const std::uint8_t> payload);

//! NAV-PVT fields in wire units (see the table above).
struct NavPvt {
  std::uint32_t itow_ms = 0;           //!< GPS time of week [ms]
  std::uint16_t year = 0;              //!< UTC year
  std::uint8_t month = 0;              //!< 1..12
  std::uint8_t day = 0;                //!< 1..31
  std::uint8_t hour = 0;               //!< 0..23
  std::uint8_t minute = 0;             //!< 0..59
  std::uint8_t second = 0;             //!< 0..60
  std::uint8_t valid = 0;              //!< validity bits
  std::uint32_t t_acc_ns = 0;          //!< time accuracy [ns]
  std::int32_t nano_ns = 0;            //!< fraction of second [ns]
  std::uint8_t fix_type = 0;           //!< FixType numbering
  std::uint8_t flags = 0;              //!< bit0 gnssFixOK, bit1 diffSoln
  std::uint8_t flags2 = 0;             //!< confirmed date/time bits
  std::uint8_t num_sv = 0;             //!< satellites used
  std::int32_t lon_1e7_deg = 0;        //!< longitude [1e-7 deg]
  std::int32_t lat_1e7_deg = 0;        //!< latitude [1e-7 deg]
  std::int32_t height_mm = 0;          //!< above ellipsoid [mm]
  std::int32_t h_msl_mm = 0;           //!< above MSL [mm]
  std::uint32_t h_acc_mm = 0;          //!< horizontal accuracy [mm]
  std::uint32_t v_acc_mm = 0;          //!< vertical accuracy [mm]
  std::int32_t vel_n_mm_s = 0;         //!< [mm/s]
  std::int32_t vel_e_mm_s = 0;         //!< [mm/s]
  std::int32_t vel_d_mm_s = 0;         //!< [mm/s]
  std::int32_t g_speed_mm_s = 0;       //!< ground speed [mm/s]
  std::int32_t head_mot_1e5_deg = 0;   //!< heading of motion [1e-5 deg]
  std::uint32_t s_acc_mm_s = 0;        //!< speed accuracy [mm/s]
  std::uint32_t head_acc_1e5_deg = 0;  //!< heading accuracy [1e-5 deg]
  std::uint16_t p_dop_0_01 = 0;        //!< position DOP [0.01]
  std::uint8_t flags3 = 0;             //!< bit0 invalidLlh
  std::int32_t head_veh_1e5_deg = 0;   //!< heading of vehicle [1e-5 deg]
  std::int16_t mag_dec_1e2_deg = 0;    //!< magnetic declination [1e-2 deg]
  std::uint16_t mag_acc_1e2_deg = 0;   //!< declination accuracy [1e-2 deg]
};

//! The 92-byte payload.
std::array<std::uint8_t, kUbxNavPvtLength> encode_nav_pvt_payload(const NavPvt& p);
//! A whole NAV-PVT frame.
std::vector<std::uint8_t> encode_nav_pvt(const NavPvt& p);
//! Decodes a payload; nullopt unless exactly 92 bytes.
std::optional<NavPvt> decode_nav_pvt(std::span<const std::uint8_t> payload);

//! Fix to NAV-PVT fields; `leap_seconds` is GPS-UTC (18 s since 2017).
NavPvt nav_pvt_from_fix(const GnssFix& fix, int leap_seconds);
//! NAV-PVT fields to a fix (satellite lists stay empty).
GnssFix fix_from_nav_pvt(const NavPvt& p);

//! A checked UBX frame.
struct UbxFrame {
  std::uint8_t cls = 0;               //!< message class
  std::uint8_t id = 0;                //!< message id
  std::vector<std::uint8_t> payload;  //!< payload bytes
};

//! Outcome of one byte fed to the reader.
enum class UbxReadStatus { kNeedMore, kFrame, kBadChecksum, kBadLength };

//! Assembles UBX frames byte by byte; resynchronises on the sync pair.
class UbxFrameReader {
 public:
  //! Feeds one byte; on kFrame the frame is in `out`.
  UbxReadStatus push(std::uint8_t byte, UbxFrame& out);
  //! True after the first sync byte until the frame ends.
  bool in_frame() const { return state_ != State::kSync1; }
  //! Forgets a partial frame.
  void reset() { state_ = State::kSync1; }

 private:
  enum class State { kSync1, kSync2, kClass, kId, kLen1, kLen2, kPayload, kCkA, kCkB };
  State state_ = State::kSync1;
  std::uint8_t cls_ = 0;
  std::uint8_t id_ = 0;
  std::uint16_t length_ = 0;
  std::uint8_t ck_a_ = 0;
  std::vector<std::uint8_t> payload_;
};

}  // namespace firmware_bridge::gnss
