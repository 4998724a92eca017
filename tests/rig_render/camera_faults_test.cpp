// Image faults: occluders cover the share of the image their geometry says,
// a frozen camera repeats its last image, a dropped frame delivers nothing.
#include "rig/render/camera_faults.hpp"

#include <gtest/gtest.h>

namespace rig::render {
namespace {

Image grey(int w, int h, std::uint8_t value) {
  Image img;
  img.width = w;
  img.height = h;
  img.stride = w;
  img.data.assign(static_cast<std::size_t>(w) * h, value);
  return img;
}

TEST(Occlusion, CableCoversItsLengthTimesItsWidth) {
  Image img = grey(400, 300, 200);
  Occlusion cable;
  cable.p0 = {0.0, 0.5};
  cable.p1 = {0.5, 0.5};
  cable.p2 = {1.0, 0.5};  // straight across the middle
  cable.size = 0.1;       // 30 px wide
  cable.softness = 0.01;
  cable.value_dn = 10;
  const double fraction = apply_occlusions(img, {cable});
  EXPECT_NEAR(fraction, 30.0 / 300.0, 0.01);
  EXPECT_EQ(img.data[150 * 400 + 200], 10);
  EXPECT_EQ(img.data[10 * 400 + 200], 200);
}

TEST(Occlusion, DanglingObjectIsADiskOfItsRadius) {
  Image img = grey(400, 400, 180);
  Occlusion blob;
  blob.kind = Occlusion::Kind::dangling_object;
  blob.p0 = {0.5, 0.5};
  blob.size = 0.1;  // radius 40 px
  const double fraction = apply_occlusions(img, {blob});
  EXPECT_NEAR(fraction, 3.14159 * 40 * 40 / (400.0 * 400.0), 0.002);
}

TEST(CameraFaultFilter, FreezeRepeatsAndDropDeliversNothing) {
  CameraFaultFilter filter;
  FrameTruth truth;
  Image first = grey(8, 8, 50);
  const Image* out = filter.process(first, {}, truth);
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->data[0], 50);
  Image second = grey(8, 8, 90);
  CameraFaults freeze;
  freeze.freeze = true;
  FrameTruth frozen_truth;
  out = filter.process(second, freeze, frozen_truth);
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->data[0], 50);
  EXPECT_TRUE(frozen_truth.frozen);
  CameraFaults drop;
  drop.drop = true;
  EXPECT_EQ(filter.process(second, drop, truth), nullptr);
  out = filter.process(second, {}, truth);
  EXPECT_EQ(out->data[0], 90);
}

}  // namespace
}  // namespace rig::render
