#pragma once
// Colour likelihood of the Challenge 3 object detector (paper Sec. 4.2, Eq. 5):
// per colour class, a max-mixture of Gaussians over trained prototype pixels in
// HSV,
//
//   L(x) = max_i exp(-1/2 sum_k ((x_k - c_ik) / sigma_k)^2),
//
// tabulated on a 20 x 20 x 20 grid over HSV so that a pixel costs one lookup
// per class. Hue is circular: its difference wraps at 1.
//
// HSV here is OpenCV's for 8-bit RGB images (cv::COLOR_RGB2HSV): H in [0, 180),
// S and V in [0, 255]; prototypes and sigmas are stored normalised to [0, 1].
#include <array>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace firmware_bridge::params {
class ParameterNode;
}

namespace autonomy::perception {

//! What a colour class is on the field.
enum class ObjectKind { disk, orange_object };
const char* object_kind_name(ObjectKind kind);

//! One trained colour: its prototypes (normalised HSV, each the mean of one labelled object).
struct ColourClass {
  std::string name;  //!< "red", "green", "blue", "yellow", "orange"
  ObjectKind kind = ObjectKind::disk;
  std::vector<cv::Vec3d> prototypes_hsv;  //!< (h, s, v) in [0, 1]
};

//! All classes and the mixture's hyperparameters (the paper's sigma_h, sigma_s, sigma_v).
struct ColourModel {
  std::vector<ColourClass> classes;
  cv::Vec3d sigma_hsv{0.04, 0.2, 0.3};  //!< standard deviations, normalised HSV [1]
  //! Index of the class called `name`, -1 if none.
  int index_of(const std::string& name) const;
};

//! Mean of pixels in normalised HSV with the hue averaged on the circle.
cv::Vec3d mean_hsv(const std::vector<cv::Vec3b>& hsv_pixels);
//! OpenCV 8-bit HSV pixel to normalised HSV.
cv::Vec3d normalise_hsv(const cv::Vec3b& hsv);
//! The mixture's likelihood of a normalised HSV value under class `c`, in [0, 1].
double mixture_likelihood(const ColourClass& c, const cv::Vec3d& sigma_hsv, const cv::Vec3d& hsv);

//! Reads a prototype file (what `train_colours` writes); throws ParameterError naming file,
//! line and key.
ColourModel load_colour_model(const std::filesystem::path& path);
ColourModel load_colour_model(const firmware_bridge::params::ParameterNode& root);
//! Writes `model` in the format load_colour_model reads; `header` becomes leading comments.
void save_colour_model(const ColourModel& model, const std::filesystem::path& path,
                       const std::string& header);

//! The mixture tabulated on the HSV grid: one likelihood byte (0..255) per class and cell.
class ColourLikelihoodTable {
 public:
  static constexpr int kGrid = 20;  //!< cells per HSV axis (paper: 20 x 20 x 20)

  explicit ColourLikelihoodTable(const ColourModel& model);
  int classes() const { return static_cast<int>(tables_.size()); }
  //! Likelihood byte of class `c` for an OpenCV 8-bit HSV pixel.
  std::uint8_t at(int c, const cv::Vec3b& hsv) const { return tables_[c][cell(hsv)]; }
  //! Likelihood images (CV_8UC1, 255 = 1) of the classes `which` for an HSV image
  //! (CV_8UC3 from cv::COLOR_RGB2HSV); out[k] belongs to which[k]. Reuses out's buffers.
  void compute(const cv::Mat& hsv, const std::vector<int>& which, std::vector<cv::Mat>& out) const;
  //! The same, with likelihood 0 wherever `valid` (CV_8UC1, 0 or 255, hsv's size) is 0:
  //! a bird's-eye image's border fill is no colour, whatever the prototypes say of black.
  void compute(const cv::Mat& hsv, const cv::Mat& valid, const std::vector<int>& which,
               std::vector<cv::Mat>& out) const;

 private:
  int cell(const cv::Vec3b& hsv) const {
    return h_cell_[hsv[0]] + s_cell_[hsv[1]] + v_cell_[hsv[2]];
  }
  std::vector<std::array<std::uint8_t, kGrid * kGrid * kGrid>> tables_;
  std::array<int, 256> h_cell_{}, s_cell_{}, v_cell_{};  //!< cell offsets per channel value
};

}  // namespace autonomy::perception
