#pragma once
// Decodes the byte stream of a receiver that interleaves NMEA 0183 sentences
// and UBX frames into typed fixes. Pure: bytes in, fixes out, counters kept.
//
// NMEA fixes are assembled per epoch: GGA and RMC carry the epoch's time of
// day; GSA, VTG and GSV belong to the epoch in progress. A fix is emitted once
// GGA, RMC and GSA of an epoch have all arrived, or, if the receiver leaves one
// out, when the next epoch starts. Every NAV-PVT yields a fix of its own.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "firmware_bridge/gnss/fix.hpp"
#include "firmware_bridge/gnss/nmea.hpp"
#include "firmware_bridge/gnss/ubx.hpp"

namespace firmware_bridge::gnss {

//! What the decoder has seen; bad input is counted here, never thrown.
struct GnssDecoderCounters {
  std::uint64_t bytes = 0;              //!< bytes fed
  std::uint64_t stray_bytes = 0;        //!< bytes outside any sentence or frame
  std::uint64_t nmea_sentences = 0;     //!< sentences with a good checksum
  std::uint64_t nmea_bad_checksum = 0;  //!< sentences dropped for their checksum
  std::uint64_t nmea_malformed = 0;     //!< cut, overlong or unparseable sentences
  std::uint64_t nmea_ignored = 0;       //!< good sentences of types we do not use
  std::uint64_t ubx_frames = 0;         //!< frames with a good checksum
  std::uint64_t ubx_bad_checksum = 0;   //!< frames dropped for their checksum
  std::uint64_t ubx_bad_length = 0;     //!< frames with an impossible length
  std::uint64_t ubx_ignored = 0;        //!< good frames of messages we do not use
  std::uint64_t fixes = 0;              //!< fixes emitted
  //! Everything that was dropped as corrupt.
  std::uint64_t bad() const {
    return nmea_bad_checksum + nmea_malformed + ubx_bad_checksum + ubx_bad_length;
  }
};

class GnssStreamDecoder {
 public:
  //! Feeds bytes; appends every completed fix to `out`; returns how many.
  std::size_t feed(std::span<const std::uint8_t> bytes, std::vector<GnssFix>& out);
  //! Emits the NMEA epoch in progress, if it has a GGA (e.g. on a read timeout).
  std::size_t flush(std::vector<GnssFix>& out);
  //! Counters since construction.
  const GnssDecoderCounters& counters() const { return counters_; }

 private:
  void push_byte(std::uint8_t byte, std::vector<GnssFix>& out);
  void on_sentence(const NmeaSentence& s, std::vector<GnssFix>& out);
  void on_ubx(const UbxFrame& f, std::vector<GnssFix>& out);
  //! Starts a new epoch at `tod` if it differs from the current one.
  void begin_epoch(std::optional<TimeOfDayNs> tod, std::vector<GnssFix>& out);
  void maybe_complete(std::vector<GnssFix>& out);
  void emit(std::vector<GnssFix>& out);

  NmeaSentenceReader nmea_;
  UbxFrameReader ubx_;
  bool ubx_sync1_seen_ = false;
  NmeaSentence sentence_;
  UbxFrame frame_;
  GnssDecoderCounters counters_;

  // The NMEA epoch being assembled.
  struct Epoch {
    std::optional<TimeOfDayNs> time_of_day_ns;
    std::optional<NmeaGga> gga;
    std::optional<NmeaRmc> rmc;
    std::optional<NmeaGsa> gsa;
    std::optional<NmeaVtg> vtg;
    std::vector<SatelliteInView> in_view;
    bool started = false;
  } epoch_;
};

}  // namespace firmware_bridge::gnss
