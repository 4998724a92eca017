#include "autonomy/perception_tool/colour_training.hpp"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::perception_tool {

using firmware_bridge::params::ParameterNode;
using perception::ColourClass;
using perception::ColourModel;
using perception::ObjectKind;
namespace fs = std::filesystem;

namespace {

cv::Mat read_rgb(const ParameterNode& entry, const fs::path& path) {
  const cv::Mat bgr = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) entry.fail("image", "a colour image OpenCV can read (" + path.string() + ")");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

// The pixels a mark selects, as a mask of the image's size.
cv::Mat mark_mask(const ParameterNode& mark, const cv::Size size, const fs::path& folder,
                  const TrainingOptions& options) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  const int ways = mark.has("rect") + mark.has("polygon") + mark.has("mask");
  if (ways != 1) mark.fail("rect", "exactly one of rect, polygon or mask");
  if (mark.has("rect")) {
    const std::vector<double> r = mark.numbers("rect", 4);
    if (!(r[2] > 1 && r[3] > 1)) mark.fail("rect", "[x, y, width, height] with a positive size");
    const cv::Point2d centre(r[0] + 0.5 * (r[2] - 1), r[1] + 0.5 * (r[3] - 1));
    const double scale = 0.5 * (1.0 - options.inset);
    cv::ellipse(mask, cv::RotatedRect(centre, cv::Size2f(r[2] * 2 * scale, r[3] * 2 * scale), 0),
                cv::Scalar(255), cv::FILLED);
  } else if (mark.has("polygon")) {
    const ParameterNode poly = mark.child("polygon");
    std::vector<cv::Point> points;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const ParameterNode p = poly.element(i);
      if (p.size() != 2) mark.fail("polygon", "a list of [x, y] points");
      points.emplace_back(static_cast<int>(std::lround(p.element(0).as_number())),
                          static_cast<int>(std::lround(p.element(1).as_number())));
    }
    if (points.size() < 3) mark.fail("polygon", "at least three points");
    cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{points}, cv::Scalar(255));
  } else {
    const fs::path path = folder / mark.text("mask");
    const cv::Mat m = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
    if (m.empty()) mark.fail("mask", "a mask image OpenCV can read (" + path.string() + ")");
    if (m.size() != size) mark.fail("mask", "a mask of the image's size");
    mask = m != 0;
  }
  return mask;
}

ColourClass& class_for(ColourModel& model, const std::string& name, ObjectKind kind,
                       const ParameterNode& mark) {
  const int i = model.index_of(name);
  if (i >= 0) {
    if (model.classes[i].kind != kind)
      mark.fail("kind", "the same kind as earlier marks of " + name);
    return model.classes[i];
  }
  ColourClass c;
  c.name = name;
  c.kind = kind;
  model.classes.push_back(std::move(c));
  return model.classes.back();
}

}  // namespace

ColourModel train_colours(const fs::path& marks_file, const TrainingOptions& options,
                          const ColourModel& base, TrainingReport& report) {
  const ParameterNode root = ParameterNode::load_file(marks_file);
  root.expect_keys({"images"});
  const fs::path folder = marks_file.parent_path();
  ColourModel model = base;
  model.sigma_hsv = options.sigma_hsv;
  const ParameterNode images = root.child("images");
  if (images.size() == 0) root.fail("images", "at least one image");
  for (std::size_t i = 0; i < images.size(); ++i) {
    const ParameterNode entry = images.element(i);
    entry.expect_keys({"image", "objects"});
    const cv::Mat rgb = read_rgb(entry, folder / entry.text("image"));
    cv::Mat hsv;
    cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
    ++report.images;
    const ParameterNode objects = entry.child("objects");
    for (std::size_t k = 0; k < objects.size(); ++k) {
      const ParameterNode mark = objects.element(k);
      mark.expect_keys({"colour", "kind", "rect", "polygon", "mask"});
      const std::string colour = mark.text("colour");
      const ObjectKind kind = mark.choice("kind", {"disk", "orange_object"}) == "disk"
                                  ? ObjectKind::disk
                                  : ObjectKind::orange_object;
      const cv::Mat mask = mark_mask(mark, rgb.size(), folder, options);
      std::vector<cv::Vec3b> pixels;
      for (int y = 0; y < hsv.rows; ++y)
        for (int x = 0; x < hsv.cols; ++x)
          if (mask.at<std::uint8_t>(y, x)) pixels.push_back(hsv.at<cv::Vec3b>(y, x));
      if (static_cast<int>(pixels.size()) < options.min_pixels)
        mark.fail("colour", "a mark of at least " + std::to_string(options.min_pixels) +
                                " pixels inside the image");
      const cv::Vec3d mean = perception::mean_hsv(pixels);
      class_for(model, colour, kind, mark).prototypes_hsv.push_back(mean);
      ++report.objects;
      char line[160];
      std::snprintf(line, sizeof line, "%s: %zu px, hsv %.3f %.3f %.3f (%s)", colour.c_str(),
                    pixels.size(), mean[0], mean[1], mean[2], entry.text("image").c_str());
      report.lines.emplace_back(line);
    }
  }
  return model;
}

}  // namespace autonomy::perception_tool
