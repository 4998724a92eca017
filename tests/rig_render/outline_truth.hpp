#pragma once
// Independent truth for where a flat shape appears in an image: its outline's world
// points projected by OpenCV (cv::projectPoints with the lens's own numbers, radial-
// tangential lenses), filled as a polygon. A renderer's label image agrees with it when
// every pixel that disagrees lies within a pixel and a half of the projected outline.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "rig/render/renderer.hpp"

namespace rig::render::test {

//! Pixels of world points seen from the optical frame `camera` through a radtan `lens`.
inline std::vector<cv::Point2d> opencv_project(const LensModel& lens, const Pose& camera,
                                               const std::vector<Eigen::Vector3d>& points) {
  const cv::Mat K =
      (cv::Mat_<double>(3, 3) << lens.fx_px, 0, lens.cx_px, 0, lens.fy_px, lens.cy_px, 0, 0, 1);
  const auto& k = lens.distortion;
  const cv::Mat d = (cv::Mat_<double>(5, 1) << k[0], k[1], k[2], k[3], k[4]);
  std::vector<cv::Point3d> object;
  for (const Eigen::Vector3d& p_world : points) {
    const Eigen::Vector3d p = camera.q_world_body.conjugate() * (p_world - camera.p_world_m);
    EXPECT_GT(p.z(), 0.0) << "the outline must lie in front of the camera";
    object.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, d, image);
  return image;
}

//! A horizontal circle's outline in the field frame.
inline std::vector<Eigen::Vector3d> circle_outline(const Eigen::Vector3d& centre, double radius,
                                                   int points = 720) {
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < points; ++i) {
    const double a = 2 * std::numbers::pi * i / points;
    out.push_back(centre + radius * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
  }
  return out;
}

//! A projected outline filled (255 inside) and its border band (within 1.5 px of it).
struct OutlineMask {
  cv::Mat inside, border;
};

//! The mask of a simple polygon of image points (sub-pixel vertices).
inline OutlineMask outline_mask(int width, int height, const std::vector<cv::Point2d>& outline) {
  constexpr int kShift = 8;
  std::vector<cv::Point> fixed;
  for (const cv::Point2d& p : outline) {
    fixed.emplace_back(static_cast<int>(std::lround(p.x * (1 << kShift))),
                       static_cast<int>(std::lround(p.y * (1 << kShift))));
  }
  const std::vector<std::vector<cv::Point>> polygons{fixed};
  OutlineMask m{cv::Mat::zeros(height, width, CV_8UC1), cv::Mat::zeros(height, width, CV_8UC1)};
  cv::fillPoly(m.inside, polygons, 255, cv::LINE_8, kShift);
  cv::polylines(m.border, polygons, true, 255, 3, cv::LINE_8, kShift);
  return m;
}

//! The mask of the convex hull of image points.
inline OutlineMask hull_mask(int width, int height, const std::vector<cv::Point2d>& points) {
  std::vector<cv::Point2f> in(points.begin(), points.end()), hull;
  cv::convexHull(in, hull);
  return outline_mask(width, height, std::vector<cv::Point2d>(hull.begin(), hull.end()));
}

//! Labelled pixels compared with an outline's mask; the disagreements are counted off the
//! border band only (on it, a pixel centre may fall either way).
struct OutlineComparison {
  int labelled = 0;           //!< pixels with one of the labels
  int inside = 0;             //!< pixels inside the outline
  int labelled_outside = 0;   //!< labelled, outside and off the border
  int inside_unlabelled = 0;  //!< inside, not labelled and off the border
};

inline OutlineComparison compare_with_outline(const std::vector<Label>& labels,
                                              const std::vector<Label>& accepted,
                                              const OutlineMask& mask) {
  OutlineComparison c;
  for (int v = 0; v < mask.inside.rows; ++v) {
    for (int u = 0; u < mask.inside.cols; ++u) {
      const Label l = labels[static_cast<std::size_t>(v) * mask.inside.cols + u];
      const bool labelled = std::find(accepted.begin(), accepted.end(), l) != accepted.end();
      const bool in = mask.inside.at<std::uint8_t>(v, u) != 0;
      const bool edge = mask.border.at<std::uint8_t>(v, u) != 0;
      c.labelled += labelled;
      c.inside += in;
      c.labelled_outside += labelled && !in && !edge;
      c.inside_unlabelled += in && !labelled && !edge;
    }
  }
  return c;
}

//! The fixed-point radiance the renderer gives `relative` (white paper in full sun is 1).
inline std::uint16_t radiance_of(float relative) {
  const float v = relative * RadianceImage::kRadianceOne;
  return static_cast<std::uint16_t>(std::clamp(v + 0.5f, 0.0f, 65535.0f));
}

}  // namespace rig::render::test
