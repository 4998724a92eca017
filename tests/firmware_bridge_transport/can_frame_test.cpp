// The wire form must be byte-identical to the kernel's struct can_frame.
#include "firmware_bridge/transport/can_frame.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>

#include <cstring>
#include <random>

namespace firmware_bridge::transport {
namespace {

can_frame kernel_frame(const CanFrame& f) {
  can_frame k{};
  k.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.remote ? CAN_RTR_FLAG : 0u);
  k.can_dlc = f.dlc;
  std::memcpy(k.data, f.data.data(), f.dlc);
  return k;
}

TEST(CanFrame, WireFormIsTheKernelLayout) {
  static_assert(sizeof(can_frame) == kCanWireSize);
  std::mt19937 rng(5);
  for (int i = 0; i < 1000; ++i) {
    CanFrame f;
    f.extended = rng() % 2;
    f.remote = rng() % 7 == 0;
    f.id = rng() & (f.extended ? 0x1FFFFFFFu : 0x7FFu);
    f.dlc = static_cast<std::uint8_t>(rng() % 9);
    for (std::size_t b = 0; b < f.dlc; ++b) f.data[b] = static_cast<std::uint8_t>(rng());
    const auto wire = encode_can_frame(f);
    const can_frame k = kernel_frame(f);
    ASSERT_EQ(std::memcmp(wire.data(), &k, sizeof k), 0) << "frame " << i;
    const auto back = decode_can_frame(wire);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, f);
  }
}

TEST(CanFrame, MalformedInputsAreRejectedByReason) {
  CanDecodeError why{};
  std::array<std::uint8_t, 16> wire = encode_can_frame(CanFrame{.id = 0x123, .dlc = 2});
  EXPECT_FALSE(decode_can_frame(std::span(wire).first(15), &why));
  EXPECT_EQ(why, CanDecodeError::wrong_size);
  auto bad = wire;
  bad[4] = 9;
  EXPECT_FALSE(decode_can_frame(bad, &why));
  EXPECT_EQ(why, CanDecodeError::bad_dlc);
  bad = wire;
  bad[1] = 0x08;  // id 0x823 without the EFF flag
  EXPECT_FALSE(decode_can_frame(bad, &why));
  EXPECT_EQ(why, CanDecodeError::bad_standard_id);
  bad = wire;
  bad[3] |= 0x20;  // CAN_ERR_FLAG
  EXPECT_FALSE(decode_can_frame(bad, &why));
  EXPECT_EQ(why, CanDecodeError::error_frame);
  bad = wire;
  bad[12] = 1;  // data beyond DLC
  EXPECT_FALSE(decode_can_frame(bad, &why));
  EXPECT_EQ(why, CanDecodeError::nonzero_padding);
}

TEST(CanFrame, Validity) {
  EXPECT_TRUE(is_valid(CanFrame{.id = 0x7FF}));
  EXPECT_FALSE(is_valid(CanFrame{.id = 0x800}));
  EXPECT_TRUE(is_valid(CanFrame{.id = 0x1FFFFFFF, .extended = true}));
  EXPECT_FALSE(is_valid(CanFrame{.id = 0x20000000, .extended = true}));
  EXPECT_FALSE(is_valid(CanFrame{.dlc = 9}));
}

}  // namespace
}  // namespace firmware_bridge::transport
