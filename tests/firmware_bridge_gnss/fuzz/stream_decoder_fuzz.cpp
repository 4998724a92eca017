// libFuzzer target: the GNSS stream decoder (NMEA 0183 and UBX interleaved).
// The input is the receiver's byte stream as it would arrive on the wire, fed
// in pieces whose size the first byte chooses. Structure-aware: the custom
// mutator repairs every NMEA "*hh" and UBX Fletcher checksum after libFuzzer's
// mutation, so mutated sentences and frames reach the field parsers instead of
// dying at the checksum. Crashes, ASan and UBSan reports are bugs; so is a
// decoder whose counters disagree with what it returned.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string_view>
#include <vector>

#include "firmware_bridge/gnss/nmea.hpp"
#include "firmware_bridge/gnss/stream_decoder.hpp"
#include "firmware_bridge/gnss/ubx.hpp"

namespace gnss = firmware_bridge::gnss;

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

// "$body*hh": rewrites hh as the checksum of body.
void repair_nmea(std::uint8_t* data, std::size_t size, std::size_t start) {
  for (std::size_t i = start + 1; i < size && i - start <= gnss::kNmeaMaxSentenceLength; ++i) {
    if (data[i] == '$' || data[i] == '\n') return;
    if (data[i] != '*' || i + 2 >= size) continue;
    const std::string_view body(reinterpret_cast<const char*>(data + start + 1), i - start - 1);
    char hex[3];
    std::snprintf(hex, sizeof hex, "%02X", gnss::nmea_checksum(body));
    data[i + 1] = static_cast<std::uint8_t>(hex[0]);
    data[i + 2] = static_cast<std::uint8_t>(hex[1]);
    return;
  }
}

// B5 62 cls id len payload ck: rewrites ck when the frame fits.
void repair_ubx(std::uint8_t* data, std::size_t size, std::size_t start) {
  if (start + 6 > size) return;
  const std::size_t length = data[start + 4] | (data[start + 5] << 8);
  if (start + 8 + length > size) return;
  const auto ck = gnss::ubx_checksum(std::span(data + start + 2, 4 + length));
  data[start + 6 + length] = ck[0];
  data[start + 7 + length] = ck[1];
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int) {
  size = LLVMFuzzerMutate(data, size, max_size);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == '$') repair_nmea(data, size, i);
    if (data[i] == gnss::kUbxSync1 && i + 1 < size && data[i + 1] == gnss::kUbxSync2)
      repair_ubx(data, size, i);
  }
  return size;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t piece = 1 + data[0] % 97;
  const std::span<const std::uint8_t> stream(data + 1, size - 1);
  gnss::GnssStreamDecoder decoder;
  std::vector<gnss::GnssFix> fixes;
  std::size_t returned = 0;
  for (std::size_t at = 0; at < stream.size(); at += piece) {
    returned += decoder.feed(stream.subspan(at, std::min(piece, stream.size() - at)), fixes);
  }
  returned += decoder.flush(fixes);
  const auto& c = decoder.counters();
  if (returned != fixes.size() || c.fixes != fixes.size() || c.bytes != stream.size()) std::abort();
  return 0;
}
