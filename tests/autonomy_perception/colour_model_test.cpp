// The colour likelihood of the Challenge 3 object detector: the tabulated
// mixture against the formula, hue on the circle, the prototype file.
#include "autonomy/perception/colour_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "firmware_bridge/params/parameter_file.hpp"

namespace ap = autonomy::perception;

namespace {

ap::ColourModel two_colours() {
  ap::ColourModel m;
  m.sigma_hsv = {0.04, 0.2, 0.3};
  m.classes.push_back({"red", ap::ObjectKind::disk, {{0.995, 0.9, 0.7}, {0.01, 0.8, 0.5}}});
  m.classes.push_back({"orange", ap::ObjectKind::orange_object, {{0.07, 0.9, 0.9}}});
  return m;
}

}  // namespace

TEST(ColourModel, MeanHueIsTakenOnTheCircle) {
  // Hues just below and above 0 (OpenCV 178 and 2 of 180) average to red, not cyan.
  const cv::Vec3d m = ap::mean_hsv({cv::Vec3b(178, 200, 100), cv::Vec3b(2, 100, 200)});
  EXPECT_LT(std::min(m[0], 1.0 - m[0]), 1e-9);
  EXPECT_NEAR(m[1], 150.0 / 255, 1e-9);
  EXPECT_NEAR(m[2], 150.0 / 255, 1e-9);
}

TEST(ColourModel, LikelihoodIsOneAtAPrototypeAndWrapsInHue) {
  const ap::ColourModel m = two_colours();
  EXPECT_NEAR(ap::mixture_likelihood(m.classes[0], m.sigma_hsv, {0.995, 0.9, 0.7}), 1.0, 1e-12);
  // 0.015 from 0.995 across the wrap: exp(-0.5 (0.02/0.04)^2) with the other channels equal.
  EXPECT_NEAR(ap::mixture_likelihood(m.classes[0], m.sigma_hsv, {0.015, 0.9, 0.7}),
              std::max(std::exp(-0.5 * 0.25), std::exp(-0.5 * ((0.005 / 0.04) * (0.005 / 0.04) +
                                                               0.25 + (0.2 / 0.3) * (0.2 / 0.3)))),
              1e-9);
  EXPECT_LT(ap::mixture_likelihood(m.classes[0], m.sigma_hsv, {0.5, 0.9, 0.7}), 1e-6);
}

TEST(ColourModel, TableHoldsTheMixtureAtEachCellCentre) {
  const ap::ColourModel m = two_colours();
  const ap::ColourLikelihoodTable table(m);
  constexpr int g = ap::ColourLikelihoodTable::kGrid;
  for (int h = 0; h < 180; h += 3)
    for (int s = 0; s < 256; s += 17)
      for (int v = 0; v < 256; v += 17) {
        // The cell the pixel falls in and its centre in normalised HSV.
        const cv::Vec3d centre{(std::min(g - 1, h * g / 180) + 0.5) / g,
                               (std::min(g - 1, s * g / 256) + 0.5) / g,
                               (std::min(g - 1, v * g / 256) + 0.5) / g};
        for (int c = 0; c < 2; ++c) {
          const double want = ap::mixture_likelihood(m.classes[c], m.sigma_hsv, centre);
          ASSERT_NEAR(table.at(c, cv::Vec3b(h, s, v)) / 255.0, want, 0.5 / 255 + 1e-12)
              << h << " " << s << " " << v;
        }
      }
}

TEST(ColourModel, ImagesGetOneLikelihoodPlanePerClass) {
  const ap::ColourModel m = two_colours();
  const ap::ColourLikelihoodTable table(m);
  cv::Mat rgb(2, 2, CV_8UC3);
  rgb.at<cv::Vec3b>(0, 0) = {200, 20, 25};    // red
  rgb.at<cv::Vec3b>(0, 1) = {240, 120, 15};   // orange
  rgb.at<cv::Vec3b>(1, 0) = {190, 160, 115};  // sand
  rgb.at<cv::Vec3b>(1, 1) = {20, 40, 200};    // blue
  cv::Mat hsv;
  cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
  std::vector<cv::Mat> out;
  table.compute(hsv, {1, 0}, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_GT(out[1].at<std::uint8_t>(0, 0), 128);  // red pixel, red plane
  EXPECT_LT(out[0].at<std::uint8_t>(0, 0), 30);   // red pixel, orange plane
  EXPECT_GT(out[0].at<std::uint8_t>(0, 1), 128);  // orange pixel, orange plane
  EXPECT_LT(out[1].at<std::uint8_t>(0, 1), 30);
  for (int c = 0; c < 2; ++c) {
    EXPECT_LT(out[c].at<std::uint8_t>(1, 0), 30) << "sand";
    EXPECT_LT(out[c].at<std::uint8_t>(1, 1), 5) << "blue";
  }
  EXPECT_THROW(table.compute(hsv, {2}, out), std::invalid_argument);
  EXPECT_THROW(table.compute(cv::Mat(2, 2, CV_8UC1), {0}, out), std::invalid_argument);
}

TEST(ColourModel, PrototypeFileRoundTripsAndNamesBadKeys) {
  const auto dir = std::filesystem::temp_directory_path() / "colour_model_test";
  std::filesystem::create_directories(dir);
  const ap::ColourModel m = two_colours();
  ap::save_colour_model(m, dir / "p.yaml", "test\nheader");
  const ap::ColourModel back = ap::load_colour_model(dir / "p.yaml");
  ASSERT_EQ(back.classes.size(), 2u);
  EXPECT_EQ(back.classes[1].name, "orange");
  EXPECT_EQ(back.classes[1].kind, ap::ObjectKind::orange_object);
  ASSERT_EQ(back.classes[0].prototypes_hsv.size(), 2u);
  EXPECT_NEAR(back.classes[0].prototypes_hsv[1][1], 0.8, 1e-4);
  EXPECT_NEAR(back.sigma_hsv[0], 0.04, 1e-4);

  auto message = [&](const std::string& text) {
    try {
      ap::load_colour_model(firmware_bridge::params::ParameterNode::load_text(text, "bad.yaml"));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  {
    const std::string e = message("sigma_hsv: [0.04, 0.2]\ncolours: {}\n");
    EXPECT_NE(e.find("sigma_hsv"), std::string::npos) << e;
  }
  {
    const std::string e = message(
        "sigma_hsv: [0.04, 0.2, 0.3]\ncolours:\n  red:\n    kind: disk\n    prototypes_hsv: "
        "[[0.1, 1.5, 0.2]]\n");
    EXPECT_NE(e.find("prototypes_hsv"), std::string::npos) << e;
    EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  }
  {
    const std::string e = message(
        "sigma_hsv: [0.04, 0.2, 0.3]\ncolours:\n  red:\n    kind: ball\n    prototypes_hsv: "
        "[[0.1, 0.5, 0.2]]\n");
    EXPECT_NE(e.find("kind"), std::string::npos) << e;
  }
}
