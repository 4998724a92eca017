#include "autonomy/perception/colour_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::perception {

using firmware_bridge::params::ParameterNode;

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kGrid = ColourLikelihoodTable::kGrid;

// Shortest distance between two hues on the unit circle [0, 1).
double hue_difference(double a, double b) {
  const double d = std::fabs(a - b);
  return std::min(d, 1.0 - d);
}
}  // namespace

const char* object_kind_name(ObjectKind kind) {
  return kind == ObjectKind::disk ? "disk" : "orange_object";
}

int ColourModel::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < classes.size(); ++i)
    if (classes[i].name == name) return static_cast<int>(i);
  return -1;
}

cv::Vec3d normalise_hsv(const cv::Vec3b& hsv) {
  return {hsv[0] / 180.0, hsv[1] / 255.0, hsv[2] / 255.0};
}

cv::Vec3d mean_hsv(const std::vector<cv::Vec3b>& hsv_pixels) {
  if (hsv_pixels.empty()) throw std::invalid_argument("mean_hsv: no pixels");
  double c = 0, s = 0, sat = 0, val = 0;
  for (const cv::Vec3b& p : hsv_pixels) {
    const cv::Vec3d n = normalise_hsv(p);
    c += std::cos(kTwoPi * n[0]);
    s += std::sin(kTwoPi * n[0]);
    sat += n[1];
    val += n[2];
  }
  const double count = static_cast<double>(hsv_pixels.size());
  double hue = std::atan2(s, c) / kTwoPi;
  if (hue < 0) hue += 1.0;
  return {hue, sat / count, val / count};
}

double mixture_likelihood(const ColourClass& c, const cv::Vec3d& sigma, const cv::Vec3d& hsv) {
  double best = 0;
  for (const cv::Vec3d& p : c.prototypes_hsv) {
    const double dh = hue_difference(hsv[0], p[0]) / sigma[0];
    const double ds = (hsv[1] - p[1]) / sigma[1];
    const double dv = (hsv[2] - p[2]) / sigma[2];
    best = std::max(best, std::exp(-0.5 * (dh * dh + ds * ds + dv * dv)));
  }
  return best;
}

ColourModel load_colour_model(const std::filesystem::path& path) {
  return load_colour_model(ParameterNode::load_file(path));
}

ColourModel load_colour_model(const ParameterNode& root) {
  root.expect_keys({"sigma_hsv", "colours"});
  ColourModel model;
  const std::vector<double> sigma = root.numbers("sigma_hsv", 3);
  for (int k = 0; k < 3; ++k) {
    if (!(sigma[k] > 1e-4 && sigma[k] <= 10.0))
      root.fail("sigma_hsv", "three standard deviations in (1e-4, 10] (normalised HSV)");
    model.sigma_hsv[k] = sigma[k];
  }
  const ParameterNode colours = root.child("colours");
  for (const std::string& name : colours.keys()) {
    const ParameterNode entry = colours.child(name);
    entry.expect_keys({"kind", "prototypes_hsv"});
    ColourClass c;
    c.name = name;
    c.kind = entry.choice("kind", {"disk", "orange_object"}) == "disk" ? ObjectKind::disk
                                                                       : ObjectKind::orange_object;
    const ParameterNode protos = entry.child("prototypes_hsv");
    for (std::size_t i = 0; i < protos.size(); ++i) {
      const ParameterNode p = protos.element(i);
      if (p.size() != 3) entry.fail("prototypes_hsv", "[h, s, v] triples");
      cv::Vec3d v;
      for (int k = 0; k < 3; ++k) {
        v[k] = p.element(k).as_number();
        if (!(v[k] >= 0.0 && v[k] <= 1.0))
          entry.fail("prototypes_hsv", "h, s and v in [0, 1] (normalised HSV)");
      }
      c.prototypes_hsv.push_back(v);
    }
    if (c.prototypes_hsv.empty()) entry.fail("prototypes_hsv", "at least one prototype");
    model.classes.push_back(std::move(c));
  }
  if (model.classes.empty()) root.fail("colours", "at least one colour");
  return model;
}

void save_colour_model(const ColourModel& model, const std::filesystem::path& path,
                       const std::string& header) {
  std::ostringstream out;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  out.precision(4);
  out << std::fixed;
  out << "sigma_hsv: [" << model.sigma_hsv[0] << ", " << model.sigma_hsv[1] << ", "
      << model.sigma_hsv[2] << "]\n";
  out << "colours:\n";
  for (const ColourClass& c : model.classes) {
    out << "  " << c.name << ":\n    kind: " << object_kind_name(c.kind)
        << "\n    prototypes_hsv:\n";
    for (const cv::Vec3d& p : c.prototypes_hsv)
      out << "      - [" << p[0] << ", " << p[1] << ", " << p[2] << "]\n";
  }
  // Written beside the target and renamed: a crash never leaves half a file.
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream file(tmp, std::ios::trunc);
    file << out.str();
    if (!file) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

ColourLikelihoodTable::ColourLikelihoodTable(const ColourModel& model) {
  for (int v = 0; v < 256; ++v) {
    h_cell_[v] = std::min(kGrid - 1, v * kGrid / 180) * kGrid * kGrid;
    s_cell_[v] = std::min(kGrid - 1, v * kGrid / 256) * kGrid;
    v_cell_[v] = std::min(kGrid - 1, v * kGrid / 256);
  }
  tables_.resize(model.classes.size());
  for (std::size_t c = 0; c < model.classes.size(); ++c) {
    for (int h = 0; h < kGrid; ++h)
      for (int s = 0; s < kGrid; ++s)
        for (int v = 0; v < kGrid; ++v) {
          const cv::Vec3d centre{(h + 0.5) / kGrid, (s + 0.5) / kGrid, (v + 0.5) / kGrid};
          const double l = mixture_likelihood(model.classes[c], model.sigma_hsv, centre);
          tables_[c][(h * kGrid + s) * kGrid + v] = static_cast<std::uint8_t>(std::lround(255 * l));
        }
  }
}

void ColourLikelihoodTable::compute(const cv::Mat& hsv, const std::vector<int>& which,
                                    std::vector<cv::Mat>& out) const {
  compute(hsv, cv::Mat(), which, out);
}

void ColourLikelihoodTable::compute(const cv::Mat& hsv, const cv::Mat& valid,
                                    const std::vector<int>& which,
                                    std::vector<cv::Mat>& out) const {
  if (hsv.type() != CV_8UC3) throw std::invalid_argument("likelihood: expects an 8-bit HSV image");
  if (!valid.empty() && (valid.type() != CV_8UC1 || valid.size() != hsv.size()))
    throw std::invalid_argument("likelihood: the valid mask must be CV_8UC1 of the image's size");
  for (int c : which)
    if (c < 0 || c >= classes()) throw std::invalid_argument("likelihood: no such colour class");
  out.resize(which.size());
  for (cv::Mat& m : out) m.create(hsv.size(), CV_8UC1);
  std::vector<const std::uint8_t*> tables;
  for (int c : which) tables.push_back(tables_[c].data());
  std::vector<std::uint8_t*> rows(which.size());
  const std::vector<std::uint8_t> all_valid(valid.empty() ? hsv.cols : 0, 0xff);
  for (int y = 0; y < hsv.rows; ++y) {
    const cv::Vec3b* px = hsv.ptr<cv::Vec3b>(y);
    // The mask is 0 or 255: AND-ing the likelihood with it needs no branch.
    const std::uint8_t* mask = valid.empty() ? all_valid.data() : valid.ptr<std::uint8_t>(y);
    for (std::size_t k = 0; k < which.size(); ++k) rows[k] = out[k].ptr<std::uint8_t>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      const int index = cell(px[x]);
      for (std::size_t k = 0; k < which.size(); ++k)
        rows[k][x] = static_cast<std::uint8_t>(tables[k][index] & mask[x]);
    }
  }
}

}  // namespace autonomy::perception
