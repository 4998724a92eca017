#pragma once
// Camera frames as `foxglove.CompressedImage` messages in JSON encoding, the
// form Foxglove's Image and 3D panels show (schema name and fields from the
// Foxglove schema documentation): timestamp {sec, nsec}, frame_id, data
// (the encoded image, base64 in JSON), format ("jpeg", "png", "webp", "avif").
// The caller encodes and downsamples the frame (e.g. with OpenCV); this file
// only wraps the bytes.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace rig::record {

//! The schema name Foxglove recognises for compressed images.
inline constexpr std::string_view kCompressedImageSchemaName = "foxglove.CompressedImage";

//! A JSON schema (jsonschema encoding) for the message below.
std::string compressed_image_json_schema();

//! One message: `t_ns` simulated time [ns], `frame_id` the camera frame,
//! `encoded` the image file bytes, `format` their format.
std::string compressed_image_json(std::uint64_t t_ns, std::string_view frame_id,
                                  std::span<const std::uint8_t> encoded, std::string_view format);

//! RFC 4648 base64 (standard alphabet, '=' padding).
std::string base64_encode(std::span<const std::uint8_t> bytes);

}  // namespace rig::record
