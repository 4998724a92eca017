// The Challenge 3 object detector on synthetic images: objects sampled densely
// on the ground and projected by OpenCV (project_points: cv::projectPoints with
// the camera file's distortion) are the truth the bird's-eye transform, the
// blob filters and the position output are checked against.
#include "autonomy/perception/object_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

#include "autonomy/perception_tool/camera_catalogue.hpp"

namespace ap = autonomy::perception;

namespace {

const std::string kModels = std::string(HILRIG_TEST_SOURCE_DIR) + "/models";

struct Paint {
  enum class Shape { disk, bar };
  Shape shape = Shape::disk;
  Eigen::Vector3d p_rel_ground_m;  // centre - body origin, NED (z: down to the top face)
  double yaw_rad = 0;
  double length_m = 0.2, width_m = 0.2;
  cv::Vec3b rgb;
};

// Sand with grain, then each object sampled every 1.5 mm and projected.
cv::Mat draw(const ap::CameraModel& cam, const Eigen::Quaterniond& q,
             const std::vector<Paint>& paint, std::uint64_t seed = 1) {
  cv::Mat img(cam.height_px(), cam.width_px(), CV_8UC3, cv::Scalar(190, 160, 117));
  cv::Mat noise(img.size(), CV_8UC3);
  cv::theRNG().state = seed;  // before the draw: the same grain whichever test ran first
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(6));
  cv::add(img, noise, img, cv::noArray(), CV_8UC3);
  const Eigen::Matrix3d R_ground_camera = q.toRotationMatrix() * cam.R_body_camera;
  const Eigen::Vector3d p_camera = q.toRotationMatrix() * cam.p_body_camera_m;
  for (const Paint& p : paint) {
    std::vector<cv::Point3d> pts;
    // Samples closer than a pixel apart, wherever the object is.
    const double depth =
        std::max(0.05, (R_ground_camera.transpose() * (p.p_rel_ground_m - p_camera)).z());
    const double step = std::min(0.0015, 0.4 * depth / cam.K()(0, 0));
    for (double a = -p.length_m / 2; a <= p.length_m / 2; a += step)
      for (double b = -p.width_m / 2; b <= p.width_m / 2; b += step) {
        if (p.shape == Paint::Shape::disk && a * a + b * b > p.length_m * p.length_m / 4) continue;
        const Eigen::Vector3d local(a * std::cos(p.yaw_rad) - b * std::sin(p.yaw_rad),
                                    a * std::sin(p.yaw_rad) + b * std::cos(p.yaw_rad), 0);
        const Eigen::Vector3d v =
            R_ground_camera.transpose() * (p.p_rel_ground_m + local - p_camera);
        pts.emplace_back(v.x(), v.y(), v.z());
      }
    std::vector<cv::Point2d> px;
    ap::project_points(cam, pts, px);
    for (const cv::Point2d& u : px) {
      const int x = static_cast<int>(std::lround(u.x)), y = static_cast<int>(std::lround(u.y));
      if (x >= 0 && y >= 0 && x < img.cols && y < img.rows) img.at<cv::Vec3b>(y, x) = p.rgb;
    }
  }
  return img;
}

cv::Vec3d hsv_of(const cv::Vec3b& rgb) {
  cv::Mat m(1, 1, CV_8UC3, cv::Scalar(rgb[0], rgb[1], rgb[2])), hsv;
  cv::cvtColor(m, hsv, cv::COLOR_RGB2HSV);
  return ap::normalise_hsv(hsv.at<cv::Vec3b>(0, 0));
}

Paint bar(const Eigen::Vector3d& p, double yaw, double length, double width, const cv::Vec3b& rgb,
          Paint::Shape shape = Paint::Shape::bar) {
  Paint out;
  out.shape = shape;
  out.p_rel_ground_m = p;
  out.yaw_rad = yaw;
  out.length_m = length;
  out.width_m = width;
  out.rgb = rgb;
  return out;
}

const cv::Vec3b kRed{200, 25, 20}, kGreen{20, 140, 35}, kBlue{20, 35, 180}, kYellow{225, 195, 20},
    kOrange{240, 115, 15};

class ObjectDetectorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    autonomy::perception_tool::CameraCatalogue cameras(kModels);
    camera_ = cameras.get("picking_colour").model;
    config_ = ap::load_object_perception_config(kModels + "/autonomy/object_perception.yaml");
    ap::ColourModel m;
    m.sigma_hsv = {0.04, 0.2, 0.3};
    const std::pair<const char*, cv::Vec3b> disks[] = {
        {"red", kRed}, {"green", kGreen}, {"blue", kBlue}, {"yellow", kYellow}};
    for (const auto& [name, rgb] : disks)
      m.classes.push_back({name, ap::ObjectKind::disk, {hsv_of(rgb)}});
    m.classes.push_back({"orange", ap::ObjectKind::orange_object, {hsv_of(kOrange)}});
    config_.colours = m;
  }
  // The top face of an object `top_m` above the ground, the body at `height_m`.
  static Paint disk(double n, double e, double height_m, const cv::Vec3b& rgb) {
    return bar({n, e, height_m - 0.02}, 0, 0.2, 0.2, rgb, Paint::Shape::disk);
  }
  ap::CameraModel camera_;
  ap::ObjectPerceptionConfig config_;
};

TEST_F(ObjectDetectorTest, FindsEachColourWhereOpenCvProjectedIt) {
  const double h = 4.0;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.12, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(-0.08, Eigen::Vector3d::UnitY());
  std::vector<Paint> paint = {disk(1.0, 0.5, h, kRed), disk(-0.8, 1.2, h, kGreen),
                              disk(0.3, -1.6, h, kBlue), disk(-1.2, -0.7, h, kYellow)};
  paint.push_back(bar({0.8, -0.9, h - 0.05}, 0.4, 2.0, 0.2, kOrange));
  ap::ObjectDetector det(camera_, config_);
  const ap::ObjectFrameResult r = det.detect(draw(camera_, q, paint), q, h);
  ASSERT_TRUE(r.searched);
  EXPECT_EQ(r.scale, 0.5);  // 30 px * 3.9 m / (0.2 m * 1114.7 px), rounded
  ASSERT_EQ(r.detections.size(), paint.size());
  const char* names[] = {"red", "green", "blue", "yellow", "orange"};
  for (std::size_t i = 0; i < paint.size(); ++i) {
    const auto it =
        std::find_if(r.detections.begin(), r.detections.end(),
                     [&](const ap::ObjectDetection& d) { return d.colour == names[i]; });
    ASSERT_NE(it, r.detections.end()) << names[i];
    EXPECT_EQ(it->kind, i < 4 ? ap::ObjectKind::disk : ap::ObjectKind::orange_object);
    EXPECT_LT((it->p_rel_ground_m.head<2>() - paint[i].p_rel_ground_m.head<2>()).norm(), 0.02)
        << names[i] << " at " << it->p_rel_ground_m.transpose();
    EXPECT_NEAR(it->p_rel_ground_m.z(), paint[i].p_rel_ground_m.z(), 1e-6);
    // The reported pixel is OpenCV's projection of the true centre.
    const Eigen::Matrix3d R = q.toRotationMatrix() * camera_.R_body_camera;
    const Eigen::Vector3d v =
        R.transpose() * (paint[i].p_rel_ground_m - q.toRotationMatrix() * camera_.p_body_camera_m);
    std::vector<cv::Point2d> px;
    ap::project_points(camera_, {cv::Point3d(v.x(), v.y(), v.z())}, px);
    EXPECT_LT(cv::norm(px[0] - it->center_px), 3.0) << names[i];
  }
}

TEST_F(ObjectDetectorTest, UpHighTheCoarseSearchFindsWhatTheFullImageShows) {
  // At 8 m s = 1: the bird's-eye image is larger than the source, and the colours are
  // first looked for at s / 2. Objects near the image's edge and a red marking too
  // large to be a disk next to a red disk.
  const double h = 8.0;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX());
  std::vector<Paint> paint = {disk(3.5, 1.0, h, kRed), disk(-2.0, 3.9, h, kGreen),
                              disk(0.4, -3.0, h, kBlue), disk(-3.8, -1.5, h, kYellow)};
  paint.push_back(bar({1.5, 2.0, h - 0.05}, 1.1, 2.0, 0.2, kOrange));
  const std::size_t objects = paint.size();
  paint.push_back(bar({3.5, 1.6, h}, 0, 0.7, 0.7, kRed));
  const cv::Mat image = draw(camera_, q, paint);
  ap::ObjectDetector coarse(camera_, config_);
  ap::ObjectPerceptionConfig whole = config_;
  whole.detector.coarse_search_above_px = 1e12;
  ap::ObjectDetector single(camera_, whole);
  const ap::ObjectFrameResult rc = coarse.detect(image, q, h);
  const ap::ObjectFrameResult rs = single.detect(image, q, h);
  EXPECT_EQ(rc.scale, 1.0);
  EXPECT_EQ(rc.coarse_scale, 0.5);
  EXPECT_EQ(rs.coarse_scale, 0.0);
  EXPECT_LT(rc.view_size.area(), rs.view_size.area() / 3);
  ASSERT_EQ(rc.detections.size(), objects);
  ASSERT_EQ(rs.detections.size(), objects);
  for (std::size_t i = 0; i < objects; ++i) {
    const auto near = [&](const ap::ObjectDetection& d) {
      return (d.p_rel_ground_m.head<2>() - paint[i].p_rel_ground_m.head<2>()).norm() < 0.05;
    };
    const auto c = std::find_if(rc.detections.begin(), rc.detections.end(), near);
    const auto w = std::find_if(rs.detections.begin(), rs.detections.end(), near);
    ASSERT_NE(c, rc.detections.end()) << i;
    ASSERT_NE(w, rs.detections.end()) << i;
    EXPECT_EQ(c->colour, w->colour);
    // The same blob at the same scale: the same position within a third of a pixel (the
    // window's grid starts on another pixel: 7 mm per pixel here); the contrast is read on
    // the coarse image's circle, so close to the single pass's.
    EXPECT_LT((c->p_rel_ground_m - w->p_rel_ground_m).norm(), 2e-3) << c->colour;
    EXPECT_NEAR(c->contrast, w->contrast, 0.1) << c->colour;
  }
}

TEST_F(ObjectDetectorTest, RejectsWrongShapesOfTheRightColour) {
  const double h = 4.0;
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  // A red 0.6 m square (marking-sized), a red 1 m x 0.1 m stripe, a yellow 0.1 m dot.
  const std::vector<Paint> paint = {
      bar({1, 1, h}, 0, 0.6, 0.6, kRed), bar({-1, 0.5, h}, 1, 1.0, 0.1, kRed),
      bar({0.5, -1.2, h}, 0, 0.08, 0.08, kYellow, Paint::Shape::disk)};
  ap::ObjectDetector det(camera_, config_);
  const ap::ObjectFrameResult r = det.detect(draw(camera_, q, paint), q, h);
  ASSERT_TRUE(r.searched);
  for (const auto& d : r.detections)
    ADD_FAILURE() << d.colour << " at " << d.p_rel_ground_m.transpose();
  EXPECT_GT(r.rejected, 0);
}

TEST_F(ObjectDetectorTest, TrackingSearchesOneColourNearTheLastPosition) {
  const double h = 3.0;
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const std::vector<Paint> paint = {disk(0.4, 0.2, h, kBlue), disk(-0.3, -0.4, h, kRed),
                                    disk(1.2, 1.5, h, kBlue)};
  const cv::Mat img = draw(camera_, q, paint);
  ap::ObjectDetector det(camera_, config_);
  const int blue = config_.colours.index_of("blue");
  det.track(blue, Eigen::Vector3d(0.5, 0.1, h - 0.02));
  const ap::ObjectFrameResult r = det.detect(img, q, h);
  EXPECT_TRUE(r.tracking);
  ASSERT_EQ(r.detections.size(), 1u);  // not the red disk, not the far blue one
  EXPECT_EQ(r.detections[0].colour, "blue");
  EXPECT_LT((r.detections[0].p_rel_ground_m.head<2>() - paint[0].p_rel_ground_m.head<2>()).norm(),
            0.02);
  EXPECT_TRUE(det.tracking());
  // Lost for more than track_max_misses frames: back to searching everything.
  const cv::Mat empty = draw(camera_, q, {});
  for (int i = 0; i <= config_.detector.track_max_misses; ++i) det.detect(empty, q, h);
  EXPECT_FALSE(det.tracking());
  EXPECT_EQ(det.detect(img, q, h).detections.size(), 3u);
}

TEST_F(ObjectDetectorTest, CloseToTheGroundAPartlyVisibleDiskStillCounts) {
  // 0.6 m above the disk, half of it out of the image's lower edge.
  const double h = 0.62 + 0.1;
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  // Image bottom edge at v = 1199 sees north offset about -(600/1114.7) * 0.5 m.
  const double n_edge = -0.5 * 600 / 1114.7 + 0.1;
  const std::vector<Paint> paint = {disk(n_edge, 0.0, h, kGreen)};
  ap::ObjectDetector det(camera_, config_);
  const ap::ObjectFrameResult r = det.detect(draw(camera_, q, paint), q, h);
  ASSERT_TRUE(r.searched);
  ASSERT_FALSE(r.detections.empty()) << r.mser_regions << " regions, " << r.rejected << " rejected";
  EXPECT_EQ(r.detections[0].colour, "green");
  EXPECT_FALSE(r.detections[0].shape_tested);
  // Its centre from its outline, within a centimetre and a half.
  EXPECT_LT((r.detections[0].p_rel_ground_m.head<2>() - paint[0].p_rel_ground_m.head<2>()).norm(),
            0.015);
}

// Over the disk at the end of a pick (the body 0.5 m high, the camera 0.1 m ahead of the
// magnet): a disk the image's edge cuts is found within 1.5 cm (its visible part's centroid
// was up to 6.5 cm off), or, too little of it left in view, not at all.
TEST_F(ObjectDetectorTest, OverTheDiskACutDiskIsFoundWhereItsOutlineSaysNotItsCentroid) {
  const double h = 0.5;
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  ap::ObjectDetector det(camera_, config_);
  int cut_found = 0;
  for (double n = -0.35; n <= 0.3; n += 0.05) {
    const std::vector<Paint> paint = {disk(n, 0.05, h, kBlue)};
    const ap::ObjectFrameResult r = det.detect(draw(camera_, q, paint), q, h);
    if (r.detections.empty()) continue;
    const double error =
        (r.detections[0].p_rel_ground_m.head<2>() - paint[0].p_rel_ground_m.head<2>()).norm();
    EXPECT_LT(error, 0.015) << "disk " << n << " m north of the body";
    cut_found += n < -0.07 || n > 0.22;  // the image's edges cut these
  }
  EXPECT_GE(cut_found, 3) << "disks partly out of the view still found";
}

TEST_F(ObjectDetectorTest, AttachedDiskIsAVeryLargeBlobOfItsColour) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  // The disk under the magnet (rig/render kDefaultMagnetBody_m: 0.39 m under the body
  // origin), 0.29 m under the camera and 0.1 m behind it: about 740 px across.
  const cv::Mat held = draw(camera_, q, {disk(0.0, 0.0, 0.41, kYellow)});
  const cv::Mat ground = draw(camera_, q, {disk(0.5, 0.5, 4.0, kYellow)});
  ap::ObjectDetector det(camera_, config_);
  const int yellow = config_.colours.index_of("yellow"), red = config_.colours.index_of("red");
  EXPECT_TRUE(det.attached(held, yellow).attached);
  EXPECT_GT(det.attached(held, yellow).area_fraction, 0.1);
  EXPECT_FALSE(det.attached(held, red).attached);
  EXPECT_FALSE(det.attached(ground, yellow).attached);
}

TEST_F(ObjectDetectorTest, BadInputIsRefusedOrSkippedNeverCrashes) {
  ap::ObjectDetector det(camera_, config_);
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  EXPECT_THROW(det.detect(cv::Mat(100, 100, CV_8UC3), q, 4), std::invalid_argument);
  EXPECT_THROW(det.detect(cv::Mat(1200, 1920, CV_8UC1), q, 4), std::invalid_argument);
  const cv::Mat img = draw(camera_, q, {});
  EXPECT_FALSE(det.detect(img, q, NAN).searched);
  EXPECT_FALSE(det.detect(img, q, 0.1).searched);
  EXPECT_FALSE(det.detect(img, Eigen::Quaterniond(0, 0, 0, 0), 4).searched);
  EXPECT_FALSE(
      det.detect(img, Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX())), 4)
          .searched);
  EXPECT_THROW(det.track(99, Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(det.attached(cv::Mat(), 0), std::invalid_argument);
}

}  // namespace
