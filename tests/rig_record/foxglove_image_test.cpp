// foxglove.CompressedImage messages: RFC 4648 base64 test vectors, and a frame
// recorded on an image channel comes back from the file with its bytes intact.
#include "rig/record/foxglove_image.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "base64_decode.hpp"
#include "rig/record/mcap_reader.hpp"
#include "rig/record/recorder.hpp"
#include "test_files.hpp"

namespace rig::record {
namespace {

std::span<const std::uint8_t> bytes_of(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(Base64, Rfc4648TestVectors) {
  EXPECT_EQ(base64_encode(bytes_of("")), "");
  EXPECT_EQ(base64_encode(bytes_of("f")), "Zg==");
  EXPECT_EQ(base64_encode(bytes_of("fo")), "Zm8=");
  EXPECT_EQ(base64_encode(bytes_of("foo")), "Zm9v");
  EXPECT_EQ(base64_encode(bytes_of("foob")), "Zm9vYg==");
  EXPECT_EQ(base64_encode(bytes_of("fooba")), "Zm9vYmE=");
  EXPECT_EQ(base64_encode(bytes_of("foobar")), "Zm9vYmFy");
  const std::uint8_t high[] = {0xFF, 0xFE, 0xFD};
  EXPECT_EQ(base64_encode(high), "//79");
}

using testing::base64_decode;

TEST(CompressedImage, FrameRoundTripsThroughARecording) {
  std::mt19937_64 rng(3);
  std::vector<std::uint8_t> jpeg(1001);
  for (auto& b : jpeg) b = static_cast<std::uint8_t>(rng());
  const auto path = testing::scratch_dir() / "image.mcap";
  {
    Recorder rec(path);
    const auto ch = rec.add_channel("/mav1/camera/down/compressed", kCompressedImageSchemaName,
                                    compressed_image_json_schema());
    rec.write(ch, 12'345'678'901, 12'345'678'901,
              compressed_image_json(12'345'678'901, "mav1/camera_down", jpeg, "jpeg"));
  }
  const auto read = read_mcap_indexed(read_file_bytes(path));
  ASSERT_TRUE(read.errors.empty()) << read.errors.front();
  ASSERT_EQ(read.messages.size(), 1u);
  EXPECT_EQ(read.schemas.at(1).name, "foxglove.CompressedImage");
  const auto schema = nlohmann::json::parse(read.schemas.at(1).data);
  EXPECT_EQ(schema["properties"]["data"]["contentEncoding"], "base64");
  const auto msg = nlohmann::json::parse(read.messages[0].data);
  EXPECT_EQ(msg["timestamp"]["sec"], 12);
  EXPECT_EQ(msg["timestamp"]["nsec"], 345'678'901);
  EXPECT_EQ(msg["frame_id"], "mav1/camera_down");
  EXPECT_EQ(msg["format"], "jpeg");
  EXPECT_EQ(base64_decode(msg["data"]), jpeg);
}

}  // namespace
}  // namespace rig::record
