#pragma once
// On-site colour training (paper Sec. 4.2; docs/colour-training.md): a few
// images with the objects marked in a small YAML file,
//
//   images:
//     - image: frame_001.png          # relative to the marks file
//       objects:
//         - {colour: red, kind: disk, rect: [x, y, width, height]}   # ellipse inside the rect
//         - {colour: orange, kind: orange_object, polygon: [[x, y], [x, y], [x, y], ...]}
//         - {colour: blue, kind: disk, mask: frame_001_blue.png}     # non-zero pixels
//
// Each marked object gives one prototype: the channel-wise mean of its pixels
// in HSV (hue on the circle). A rectangle marks a disk: the pixels used are those
// of the ellipse inscribed in it, shrunk by `inset` so the ground at the rim stays out.
#include <filesystem>
#include <string>
#include <vector>

#include "autonomy/perception/colour_model.hpp"

namespace autonomy::perception_tool {

struct TrainingOptions {
  cv::Vec3d sigma_hsv{0.04, 0.2, 0.3};  //!< the mixture's standard deviations
  double inset = 0.2;                   //!< share of a rectangle's ellipse left out at its rim
  int min_pixels = 20;                  //!< marks with fewer pixels are refused
};

struct TrainingReport {
  int images = 0;
  int objects = 0;
  std::vector<std::string> lines;  //!< one line per prototype (colour, pixels, mean HSV)
};

//! Reads the marks file and its images and returns the trained model; `base` (may be
//! empty) is extended: its colours keep their prototypes. Throws ParameterError (marks
//! file: file, line, key) or std::invalid_argument (an image).
perception::ColourModel train_colours(const std::filesystem::path& marks_file,
                                      const TrainingOptions& options,
                                      const perception::ColourModel& base, TrainingReport& report);

}  // namespace autonomy::perception_tool
