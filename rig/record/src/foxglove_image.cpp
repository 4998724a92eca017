#include "rig/record/foxglove_image.hpp"

#include <nlohmann/json.hpp>

namespace rig::record {

std::string compressed_image_json_schema() {
  const nlohmann::ordered_json time = {
      {"type", "object"},
      {"properties",
       {{"sec", {{"type", "integer"}, {"minimum", 0}}},
        {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}}};
  const nlohmann::ordered_json schema = {
      {"title", kCompressedImageSchemaName},
      {"description", "Compressed camera image (rig camera renderer, downsampled)"},
      {"type", "object"},
      {"properties",
       {{"timestamp", time},
        {"frame_id", {{"type", "string"}}},
        {"data", {{"type", "string"}, {"contentEncoding", "base64"}}},
        {"format", {{"type", "string"}}}}},
      {"required", {"timestamp", "frame_id", "data", "format"}}};
  return schema.dump();
}

std::string compressed_image_json(std::uint64_t t_ns, std::string_view frame_id,
                                  std::span<const std::uint8_t> encoded, std::string_view format) {
  const nlohmann::ordered_json msg = {
      {"timestamp", {{"sec", t_ns / 1'000'000'000}, {"nsec", t_ns % 1'000'000'000}}},
      {"frame_id", frame_id},
      {"data", base64_encode(encoded)},
      {"format", format}};
  return msg.dump();
}

std::string base64_encode(std::span<const std::uint8_t> bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t v = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
    for (int k = 3; k >= 0; --k) out += kAlphabet[(v >> (6 * k)) & 0x3F];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    std::uint32_t v = bytes[i] << 16;
    if (rest == 2) v |= bytes[i + 1] << 8;
    out += kAlphabet[(v >> 18) & 0x3F];
    out += kAlphabet[(v >> 12) & 0x3F];
    out += rest == 2 ? kAlphabet[(v >> 6) & 0x3F] : '=';
    out += '=';
  }
  return out;
}

}  // namespace rig::record
