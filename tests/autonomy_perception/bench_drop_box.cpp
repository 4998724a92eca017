// DropBoxFinder per frame on one core, on the bird's-eye view of an 8 m
// height at the scale the parameters imply: s = clamp(target_box_px h / (r f),
// 0.1, 1) rounded to 0.1, for the picking camera (models/cameras/
// picking_colour.yaml: 1920 x 1200 px, f = 1114.7 px), r the shorter box side.
// That is s = 0.3, 576 x 360 px at 41.8 px/m (the box about 42 px wide).
// Run: build/bench/bench_drop_box
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "autonomy/perception/drop_box_finder.hpp"

namespace {

using autonomy::perception::DropBoxFinder;
using autonomy::perception::DropBoxParams;

constexpr double kFocalPx = 1114.7;
constexpr double kWidthPx = 1920, kHeightPx = 1200;
constexpr double kHeightM = 8.0;

struct View {
  cv::Mat image;
  double px_per_m = 0;
};

std::vector<cv::Point> rect(cv::Point2d c, double yaw, double lx, double ly) {
  const cv::Point2d ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
  std::vector<cv::Point> p;
  for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    const cv::Point2d q = c + 0.5 * (a * lx * ex + b * ly * ey);
    p.emplace_back(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
  }
  return p;
}

View make_view(bool with_box) {
  cv::setNumThreads(1);
  const DropBoxParams p;
  const double r = std::min(p.size_x_m, p.size_y_m);
  const double s =
      std::round(std::clamp(p.target_box_px * kHeightM / (r * kFocalPx), 0.1, 1.0) * 10) / 10;
  View v;
  v.px_per_m = s * kFocalPx / kHeightM;
  const double m = v.px_per_m;
  const cv::Size size(static_cast<int>(kWidthPx * s), static_cast<int>(kHeightPx * s));
  cv::Mat img(size, CV_8UC3, cv::Scalar(194, 160, 110));
  cv::RNG rng(7);
  cv::Mat noise(size, CV_8UC3);
  rng.fill(noise, cv::RNG::NORMAL, 0, 10);
  cv::GaussianBlur(noise, noise, cv::Size(), 0.8);
  img += noise;
  for (int i = 0; i < 3; ++i) {
    const double a = 0.3 + i * 1.3;
    const cv::Point2d c(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const cv::Point2d d = 2000.0 * cv::Point2d(std::cos(a), std::sin(a));
    cv::line(img, c - d, c + d, cv::Scalar(240, 240, 236), static_cast<int>(0.12 * m), cv::LINE_AA);
  }
  cv::fillConvexPoly(img, rect({0.2 * size.width, 0.3 * size.height}, 0.4, 2 * m, 0.2 * m),
                     cv::Scalar(235, 110, 20), cv::LINE_AA);
  for (int i = 0; i < 6; ++i)
    cv::circle(img, cv::Point(rng.uniform(0, size.width), rng.uniform(0, size.height)),
               static_cast<int>(0.1 * m), cv::Scalar(200, 30, 30), cv::FILLED, cv::LINE_AA);
  if (with_box) {
    const cv::Point2d c(0.6 * size.width, 0.55 * size.height);
    cv::fillConvexPoly(img, rect(c, 0.3, m, m), cv::Scalar(40, 60, 140), cv::LINE_AA);
    cv::fillConvexPoly(img, rect(c, 0.3, 0.88 * m, 0.88 * m), cv::Scalar(110, 110, 118),
                       cv::LINE_AA);
  }
  for (int i = 0; i < 200; ++i)
    img.at<cv::Vec3b>(rng.uniform(0, size.height), rng.uniform(0, size.width)) =
        cv::Vec3b(255, 255, 255);
  v.image = img;
  return v;
}

void run(benchmark::State& state, bool with_box) {
  const View v = make_view(with_box);
  DropBoxFinder finder{DropBoxParams{}};
  if (finder.find(v.image, v.px_per_m).has_value() != with_box)
    state.SkipWithError("unexpected detection result");
  for (auto _ : state) benchmark::DoNotOptimize(finder.find(v.image, v.px_per_m));
  state.counters["segments"] = finder.stats().segments;
  state.counters["pairs"] = finder.stats().pairs;
  state.counters["hypotheses"] = finder.stats().hypotheses;
  state.counters["verified"] = finder.stats().verified;
  state.counters["px_per_m"] = v.px_per_m;
  state.counters["width_px"] = v.image.cols;
}

void BM_DropBoxFrame8m(benchmark::State& state) {
  run(state, true);
}
void BM_DropBoxNoBox8m(benchmark::State& state) {
  run(state, false);
}
BENCHMARK(BM_DropBoxFrame8m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DropBoxNoBox8m)->Unit(benchmark::kMillisecond);

}  // namespace
