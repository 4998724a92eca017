// DropBoxFinder on synthetic bird's-eye images with known geometry: sand
// texture, painted white lines, coloured markings and disks, orange bars,
// shadows, glints, noise and invalid areas; the box two-coloured with a
// differing floor. Scenes are drawn at 4x and area-averaged, so edges are
// anti-aliased at the true sub-pixel position.
//
// Counts and seed: DROP_BOX_TEST_COUNT (scenes per property test, default
// 100) and DROP_BOX_TEST_SEED (default 1). DROP_BOX_TEST_DUMP=DIR writes the
// images of failing scenes there.
#include "autonomy/perception/drop_box_finder.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

#include "firmware_bridge/params/parameter_file.hpp"

namespace {

using autonomy::perception::DropBoxCandidate;
using autonomy::perception::DropBoxFinder;
using autonomy::perception::DropBoxParams;
using autonomy::perception::DropBoxView;
using firmware_bridge::params::ParameterError;
using firmware_bridge::params::ParameterNode;

constexpr double kPi = M_PI;
constexpr int kSuper = 4;  // drawing supersampling

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::atoi(v) : fallback;
}
int scene_count() {
  return env_int("DROP_BOX_TEST_COUNT", 100);
}
std::uint64_t base_seed() {
  return static_cast<std::uint64_t>(env_int("DROP_BOX_TEST_SEED", 1));
}

using Quad = std::array<cv::Point2d, 4>;

//! Rectangle corners [px], counter-clockwise as displayed; side 0 along `yaw` with `len_x`.
Quad rectangle(cv::Point2d centre, double yaw, double len_x, double len_y) {
  const cv::Point2d ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
  // Displayed (v down) counter-clockwise: 0 -> +x, then -y.
  const cv::Point2d c0 = centre - 0.5 * len_x * ex + 0.5 * len_y * ey;
  return {c0, c0 + len_x * ex, c0 + len_x * ex - len_y * ey, c0 - len_y * ey};
}

double shoelace(const Quad& q) {
  double s = 0;
  for (int i = 0; i < 4; ++i) s += q[i].x * q[(i + 1) % 4].y - q[(i + 1) % 4].x * q[i].y;
  return s;
}

//! Largest corner distance [px] for the best cyclic correspondence (same winding).
double corner_error_px(const Quad& found, const Quad& truth) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < 4; ++r) {
    double worst = 0;
    for (int i = 0; i < 4; ++i) {
      const cv::Point2d d = found[i] - truth[(i + r) % 4];
      worst = std::max(worst, std::hypot(d.x, d.y));
    }
    best = std::min(best, worst);
  }
  return best;
}

double angle_error(double a, double b, double period) {
  double d = std::fmod(std::abs(a - b), period);
  return std::min(d, period - d);
}

struct SceneSpec {
  int width = 600, height = 400;
  double px_per_m = 48;
  bool box = true;
  double box_x_m = 1.0, box_y_m = 1.0;
  bool size_jitter = true;  // true box sides within +/- 8 % of box_x_m, box_y_m
  int lines = 2;
  bool grid = false;  // two pairs of painted lines 1 m apart, perpendicular
  int bars = 1;
  int disks = 4;
  int markings = 2;
  bool shadow = true;
  int glints = 150;
  double noise_sigma = 4;
  bool invalid_band = true;  // an invalid area along one image side
  bool isoluminant = false;  // walls and floor differ from the sand only in hue
  // Walls seen at an angle, as a camera wall_parallax x the rim's distance above the rim
  // sees them (0.3 m walls from 8 m: 0.036) from a nadir 1-4 m from the box: their feet
  // appear nearer the nadir, the walls facing it show their outer faces outside the rim.
  // Else each side shows an inner wall 3-12 cm wide.
  bool parallax = false;
  double wall_parallax = 0.036;
};

struct Scene {
  cv::Mat image, mask;
  double px_per_m = 0;
  bool has_box = false;
  Quad corners{};                   // truth [px]
  std::optional<DropBoxView> view;  // with SceneSpec::parallax
  double yaw = 0;                   // truth, side 0 [rad]
  double size_x_m = 0, size_y_m = 0;
};

const cv::Scalar kSand(194, 160, 110);
const std::array<cv::Scalar, 8> kPalette = {cv::Scalar(40, 60, 140),   cv::Scalar(170, 40, 40),
                                            cv::Scalar(110, 110, 118), cv::Scalar(238, 238, 235),
                                            cv::Scalar(50, 120, 60),   cv::Scalar(30, 30, 30),
                                            cv::Scalar(90, 40, 120),   cv::Scalar(240, 200, 40)};

class Painter {
 public:
  Painter(int w, int h)
      : big_(h * kSuper, w * kSuper, CV_8UC3, kSand),
        sand_(h * kSuper, w * kSuper, CV_8UC1, cv::Scalar(255)),
        shadow_(h * kSuper, w * kSuper, CV_8UC1, cv::Scalar(0)) {}

  void polygon(const std::vector<cv::Point2d>& pts, const cv::Scalar& colour) {
    const std::vector<cv::Point> p = fixed(pts);
    cv::fillPoly(big_, std::vector<std::vector<cv::Point>>{p}, colour, cv::LINE_8, kShift);
    cv::fillPoly(sand_, std::vector<std::vector<cv::Point>>{p}, cv::Scalar(0), cv::LINE_8, kShift);
    cv::fillPoly(shadow_, std::vector<std::vector<cv::Point>>{p}, cv::Scalar(0), cv::LINE_8,
                 kShift);
  }
  void shadow(const std::vector<cv::Point2d>& pts) {
    cv::fillPoly(shadow_, std::vector<std::vector<cv::Point>>{fixed(pts)}, cv::Scalar(255),
                 cv::LINE_8, kShift);
  }
  void disk(cv::Point2d c, double r_px, const cv::Scalar& colour) {
    std::vector<cv::Point2d> pts;
    for (int i = 0; i < 48; ++i)
      pts.push_back(c + r_px * cv::Point2d(std::cos(i * kPi / 24), std::sin(i * kPi / 24)));
    polygon(pts, colour);
  }
  //! A thick straight band from a to b.
  void band(cv::Point2d a, cv::Point2d b, double width_px, const cv::Scalar& colour) {
    const cv::Point2d d = b - a;
    const cv::Point2d n = cv::Point2d(-d.y, d.x) * (0.5 * width_px / std::hypot(d.x, d.y));
    polygon({a + n, b + n, b - n, a - n}, colour);
  }

  //! Downsamples, then adds sand texture, lighting, shadow, noise and glints.
  cv::Mat finish(cv::RNG& rng, const SceneSpec& spec) const {
    const cv::Size size(spec.width, spec.height);
    cv::Mat img, sand8, shadow8;
    cv::resize(big_, img, size, 0, 0, cv::INTER_AREA);
    cv::resize(sand_, sand8, size, 0, 0, cv::INTER_AREA);
    cv::resize(shadow_, shadow8, size, 0, 0, cv::INTER_AREA);
    cv::Mat f;
    img.convertTo(f, CV_32FC3);
    cv::Mat sand, shade;
    sand8.convertTo(sand, CV_32F, 1.0 / 255);
    shadow8.convertTo(shade, CV_32F, 1.0 / 255);
    // Sand: grain (fine, blurred noise) and slow colour variation, on sand pixels only.
    cv::Mat grain(size, CV_32F), slow_small(size / 16 + cv::Size(2, 2), CV_32F), slow;
    rng.fill(grain, cv::RNG::NORMAL, 0, 16);
    cv::GaussianBlur(grain, grain, cv::Size(), 0.8);
    rng.fill(slow_small, cv::RNG::NORMAL, 0, 10);
    cv::resize(slow_small, slow, size, 0, 0, cv::INTER_CUBIC);
    // Wind ripples: faint, 0.1-0.3 m wavelength.
    const double wl = (0.1 + 0.2 * rng.uniform(0.0, 1.0)) * spec.px_per_m;
    const double ra = rng.uniform(0.0, kPi);
    for (int y = 0; y < size.height; ++y) {
      float* g = grain.ptr<float>(y);
      const float* s = slow.ptr<float>(y);
      const float* w = sand.ptr<float>(y);
      const float* sh = shade.ptr<float>(y);
      cv::Vec3f* px = f.ptr<cv::Vec3f>(y);
      for (int x = 0; x < size.width; ++x) {
        const double ripple = 4.0 * std::sin(2 * kPi * (x * std::cos(ra) + y * std::sin(ra)) / wl);
        const float add = static_cast<float>(w[x] * (g[x] + s[x] + ripple));
        const float dark = 1.0f - 0.45f * sh[x];
        for (int c = 0; c < 3; ++c) px[x][c] = (px[x][c] + add) * dark;
      }
    }
    cv::Mat noise(size, CV_32FC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, spec.noise_sigma);
    f += noise;
    f.convertTo(img, CV_8UC3);
    for (int i = 0; i < spec.glints; ++i) {
      const int x = rng.uniform(0, size.width - 1), y = rng.uniform(0, size.height - 1);
      const int s = rng.uniform(0, 3) == 0 ? 2 : 1;
      img(cv::Rect(x, y, s, s)).setTo(cv::Scalar(255, 255, 255));
    }
    return img;
  }

 private:
  static constexpr int kShift = 4;
  static std::vector<cv::Point> fixed(const std::vector<cv::Point2d>& pts) {
    std::vector<cv::Point> p;
    for (const cv::Point2d& q : pts) {
      // Small-image pixel centres at integers -> big-image pixel centres at integers.
      const cv::Point2d b = (q + cv::Point2d(0.5, 0.5)) * kSuper - cv::Point2d(0.5, 0.5);
      p.emplace_back(static_cast<int>(std::lround(b.x * (1 << kShift))),
                     static_cast<int>(std::lround(b.y * (1 << kShift))));
    }
    return p;
  }
  cv::Mat big_, sand_, shadow_;
};

std::vector<cv::Point2d> to_vector(const Quad& q) {
  return {q.begin(), q.end()};
}

cv::Point2d lerp(cv::Point2d a, cv::Point2d b, double t) {
  return a + t * (b - a);
}

//! A long line across the whole image through `p` with direction angle `a`.
void painted_line(Painter& paint, const SceneSpec& s, cv::Point2d p, double a, double width_m) {
  const double l = 2.0 * (s.width + s.height);
  const cv::Point2d d(std::cos(a), std::sin(a));
  paint.band(p - l * d, p + l * d, width_m * s.px_per_m, cv::Scalar(240, 240, 236));
}

Scene make_scene(const SceneSpec& spec, std::uint64_t seed) {
  cv::RNG rng(seed * 7919 + 17);
  Scene sc;
  sc.px_per_m = spec.px_per_m;
  const double m = spec.px_per_m;
  Painter paint(spec.width, spec.height);
  const cv::Point2d image_centre(spec.width / 2.0, spec.height / 2.0);

  // The invalid band: a tilted half-plane cutting into one image side.
  const int side = rng.uniform(0, 4);
  const double cut = rng.uniform(0.06, 0.14);
  const double tilt = rng.uniform(-0.25, 0.25);
  auto invalid = [&](cv::Point2d p) {
    if (!spec.invalid_band) return false;
    const double u = p.x / spec.width, v = p.y / spec.height;
    switch (side) {
      case 0:
        return u < cut + tilt * (v - 0.5);
      case 1:
        return u > 1 - cut + tilt * (v - 0.5);
      case 2:
        return v < cut + tilt * (u - 0.5);
      default:
        return v > 1 - cut + tilt * (u - 0.5);
    }
  };

  // The box pose (drawn last, on top).
  // Size: a common scale error (height) and a small independent one.
  const double scale = spec.size_jitter ? rng.uniform(0.9, 1.1) : 1.0;
  const double bx = spec.box_x_m * scale * (spec.size_jitter ? rng.uniform(0.98, 1.02) : 1.0);
  const double by = spec.box_y_m * scale * (spec.size_jitter ? rng.uniform(0.98, 1.02) : 1.0);
  const double radius = 0.5 * std::hypot(bx, by) * m;
  cv::Point2d centre = image_centre;
  for (int tries = 0; tries < 1000; ++tries) {
    centre = cv::Point2d(rng.uniform(radius + 10, spec.width - radius - 10),
                         rng.uniform(radius + 10, spec.height - radius - 10));
    bool ok = true;
    for (int k = 0; k < 16 && ok; ++k) {
      const double a = k * kPi / 8;
      ok = !invalid(centre + (radius + 8) * cv::Point2d(std::cos(a), std::sin(a)));
    }
    if (ok) break;
  }
  const double yaw = rng.uniform(0.0, 2 * kPi);
  const Quad outline = rectangle(centre, yaw, bx * m, by * m);
  const double keep_out = spec.box ? radius + 0.25 * m : 0.0;
  auto free_at = [&](cv::Point2d p, double r) {
    return std::hypot(p.x - centre.x, p.y - centre.y) > keep_out + r;
  };
  auto random_point = [&]() {
    return cv::Point2d(rng.uniform(0.0, 1.0 * spec.width), rng.uniform(0.0, 1.0 * spec.height));
  };

  // Painted lines (they may pass under the box).
  const double line_angle = rng.uniform(0.0, kPi);
  for (int i = 0; i < spec.lines; ++i) {
    const double a = i % 2 == 0 ? line_angle + rng.uniform(-0.02, 0.02)
                                : line_angle + kPi / 2 + rng.uniform(-0.3, 0.3);
    painted_line(paint, spec, random_point(), a, rng.uniform(0.10, 0.15));
  }
  if (spec.grid) {
    const cv::Point2d p = image_centre + cv::Point2d(rng.uniform(-60, 60), rng.uniform(-40, 40));
    const double a = rng.uniform(0.0, kPi);
    const cv::Point2d d(std::cos(a), std::sin(a)), n(-std::sin(a), std::cos(a));
    const double w = 0.12, gap = (rng.uniform(0.95, 1.05) + w) * m;
    for (double o : {-0.5, 0.5}) {
      painted_line(paint, spec, p + o * gap * n, a, w);
      painted_line(paint, spec, p + o * gap * d, a + kPi / 2, w);
    }
  }
  // Coloured markings: thick painted strokes 1-3 m long.
  for (int i = 0; i < spec.markings; ++i) {
    const cv::Point2d a = random_point();
    const double ang = rng.uniform(0.0, 2 * kPi), len = rng.uniform(1.0, 3.0) * m;
    const cv::Point2d b = a + len * cv::Point2d(std::cos(ang), std::sin(ang));
    bool ok = true;
    for (double t = 0; t <= 1.0; t += 0.05) ok = ok && free_at(lerp(a, b, t), 0.1 * m);
    if (ok) paint.band(a, b, 0.1 * m, kPalette[rng.uniform(0, 8)]);
  }
  // The box's shadow on the ground.
  if (spec.box && spec.shadow) {
    const double sl = rng.uniform(0.05, 0.25) * m, sa = rng.uniform(0.0, 2 * kPi);
    std::vector<cv::Point2d> s;
    for (const cv::Point2d& c : outline)
      s.push_back(c + sl * cv::Point2d(std::cos(sa), std::sin(sa)));
    paint.shadow(s);
  }
  // Orange bars 2 m x 0.2 m and disks 0.2 m.
  for (int i = 0; i < spec.bars; ++i) {
    for (int tries = 0; tries < 50; ++tries) {
      const cv::Point2d c = random_point();
      if (!free_at(c, 1.05 * m)) continue;
      paint.polygon(to_vector(rectangle(c, rng.uniform(0.0, kPi), 2.0 * m, 0.2 * m)),
                    cv::Scalar(235, 110, 20));
      break;
    }
  }
  for (int i = 0; i < spec.disks; ++i) {
    for (int tries = 0; tries < 50; ++tries) {
      const cv::Point2d c = random_point();
      if (!free_at(c, 0.12 * m)) continue;
      paint.disk(c, 0.1 * m, kPalette[rng.uniform(0, 8)]);
      break;
    }
  }
  // The box: walls in two colours, a floor in a third, a logo.
  if (spec.box) {
    // Walls not white: a white wall on a white painted line has no edge to find.
    const std::array<int, 7> walls = {0, 1, 2, 4, 5, 6, 7};
    const int ia = walls[rng.uniform(0, 7)];
    int ib = walls[rng.uniform(0, 6)];
    if (ib == ia) ib = walls[6];
    const int ic = rng.uniform(0, 8);
    cv::Scalar wall_a = kPalette[ia], wall_b = kPalette[ib], floor = kPalette[ic];
    if (spec.isoluminant) {  // the sand's luminance (Rec. 601, about 164), other hues
      wall_a = cv::Scalar(120, 190, 150);
      wall_b = cv::Scalar(225, 135, 215);
      floor = cv::Scalar(150, 176, 170);
    }
    const double split = rng.uniform(0.3, 0.7);
    const double box_scale = std::min(bx, by);
    const cv::Point2d ex = (outline[1] - outline[0]) * (1.0 / (bx * m));
    const cv::Point2d ey = (outline[0] - outline[3]) * (1.0 / (by * m));
    const cv::Point2d o = outline[3];  // corner at (0, 0) of the box frame (x along ex, y ey)
    auto at = [&](double x, double y) { return o + x * ex + y * ey; };
    double x0, x1, y0, y1;  // the floor seen, box frame [px]
    if (spec.parallax) {
      // The feet: the rim outline scaled by 1 - k about the nadir. The walls' outer faces
      // (in another light) lie between the feet and the rim; through the rim the floor
      // shows where the feet enclose it.
      const double k = spec.wall_parallax, a = rng.uniform(0.0, 2 * kPi);
      const cv::Point2d nadir =
          centre + rng.uniform(1.0, 4.0) * m * cv::Point2d(std::cos(a), std::sin(a));
      std::vector<cv::Point2d> feet;
      for (const cv::Point2d& c : outline) feet.push_back(nadir + (1 - k) * (c - nadir));
      paint.polygon(feet, 0.8 * wall_a);
      const double nx = (nadir - o).dot(ex), ny = (nadir - o).dot(ey);
      x0 = std::max(0.0, k * nx);
      x1 = std::min(bx * m, k * nx + (1 - k) * bx * m);
      y0 = std::max(0.0, k * ny);
      y1 = std::min(by * m, k * ny + (1 - k) * by * m);
      sc.view = DropBoxView{nadir, k};
    } else {
      // Each side's inner wall, 3 to 12 cm for a 1 m box (scaled with the box).
      std::array<double, 4> inset;
      for (double& v : inset) v = rng.uniform(0.03, 0.12) * box_scale * m;
      x0 = inset[0], x1 = bx * m - inset[1], y0 = inset[2], y1 = by * m - inset[3];
    }
    paint.polygon(to_vector(outline), wall_a);
    paint.polygon({lerp(outline[0], outline[1], split), outline[1], outline[2],
                   lerp(outline[3], outline[2], split)},
                  wall_b);
    paint.polygon({at(x0, y0), at(x1, y0), at(x1, y1), at(x0, y1)}, floor);
    paint.disk(at(0.5 * (x0 + x1), 0.5 * (y0 + y1)), 0.15 * box_scale * m,
               kPalette[rng.uniform(0, 8)]);
    sc.has_box = true;
    sc.corners = outline;
    sc.yaw = yaw;
    sc.size_x_m = bx;
    sc.size_y_m = by;
  }
  sc.image = paint.finish(rng, spec);
  sc.mask = cv::Mat(sc.image.size(), CV_8UC1, cv::Scalar(255));
  if (spec.invalid_band) {
    for (int y = 0; y < sc.image.rows; ++y)
      for (int x = 0; x < sc.image.cols; ++x)
        if (invalid(cv::Point2d(x, y))) {
          sc.mask.at<uchar>(y, x) = 0;
          sc.image.at<cv::Vec3b>(y, x) = cv::Vec3b(0, 0, 0);
        }
  }
  return sc;
}

//! With DROP_BOX_TEST_DUMP set: the image at 2x, truth in green, the detection in red.
void dump(const Scene& sc, const std::string& name,
          const std::optional<DropBoxCandidate>& found = std::nullopt) {
  const char* dir = std::getenv("DROP_BOX_TEST_DUMP");
  if (dir == nullptr) return;
  cv::Mat bgr;
  cv::cvtColor(sc.image, bgr, cv::COLOR_RGB2BGR);
  cv::resize(bgr, bgr, cv::Size(), 2, 2, cv::INTER_NEAREST);
  auto draw = [&](const Quad& q, const cv::Scalar& colour) {
    for (int i = 0; i < 4; ++i)
      cv::line(bgr, 2 * q[i] + cv::Point2d(0.5, 0.5), 2 * q[(i + 1) % 4] + cv::Point2d(0.5, 0.5),
               colour, 1, cv::LINE_AA);
    cv::circle(bgr, 2 * q[0], 4, colour);
  };
  if (sc.has_box) draw(sc.corners, cv::Scalar(0, 255, 0));
  if (found) draw(found->corners_px, cv::Scalar(0, 0, 255));
  cv::imwrite(std::string(dir) + "/" + name + ".png", bgr);
  if (sc.has_box) {  // and a close-up
    const cv::Point2d c = sc.corners[0] + sc.corners[2];
    const int r = static_cast<int>(1.2 * sc.px_per_m * std::max(sc.size_x_m, sc.size_y_m)) + 10;
    const cv::Rect roi = cv::Rect(cvRound(c.x) - r, cvRound(c.y) - r, 2 * r, 2 * r) &
                         cv::Rect(0, 0, bgr.cols, bgr.rows);
    cv::Mat up;
    cv::resize(bgr(roi), up, cv::Size(), 3, 3, cv::INTER_NEAREST);
    cv::imwrite(std::string(dir) + "/" + name + "_zoom.png", up);
  }
}

double px_per_m_for(std::uint64_t seed) {
  cv::RNG rng(seed * 31 + 5);
  return rng.uniform(40.0, 60.0);
}

//! What expect_found demands.
struct Demand {
  double min_found = 1.0;      //!< share of scenes with a detection
  double min_accurate = 0.97;  //!< share of scenes with corners < 0.1 m and yaw < 3 deg
  double max_error_m = 0.15;   //!< largest corner error in any detection [m]
  double max_yaw_deg = 5.0;    //!< largest yaw error in any detection [deg]
  double density = 1.0;        //!< px_per_m factor (the caller's scale for a small box)
  bool grey = false;           //!< run on the CV_8UC1 luminance image
};

//! Finds the box in `count` scenes; checks corners (the 10 cm goal), yaw, sizes, winding.
void expect_found(const DropBoxParams& params, SceneSpec spec, int count, std::uint64_t seed0,
                  const std::string& tag, const Demand& demand = {}) {
  DropBoxFinder finder(params);
  const bool square = std::abs(params.size_x_m - params.size_y_m) < 1e-9;
  const double period = square ? kPi / 2 : kPi;
  int found = 0, accurate = 0;
  double worst_m = 0, worst_yaw = 0;
  for (int i = 0; i < count; ++i) {
    const std::uint64_t seed = seed0 + static_cast<std::uint64_t>(i);
    spec.px_per_m = demand.density * px_per_m_for(seed);
    const Scene sc = make_scene(spec, seed);
    cv::Mat image = sc.image;
    if (demand.grey) cv::cvtColor(sc.image, image, cv::COLOR_RGB2GRAY);
    const std::optional<DropBoxCandidate> c = finder.find(image, sc.px_per_m, sc.mask, sc.view);
    if (!c) {
      std::printf(
          "  %s seed %llu: no box (segments %d, pairs %d, hypotheses %d; rejected: "
          "support %d, fit %d, angle %d, size %d, extension %d)\n",
          tag.c_str(), static_cast<unsigned long long>(seed), finder.stats().segments,
          finder.stats().pairs, finder.stats().hypotheses, finder.stats().rejected_support,
          finder.stats().rejected_fit, finder.stats().rejected_angle, finder.stats().rejected_size,
          finder.stats().rejected_extension);
      dump(sc, tag + "_miss_" + std::to_string(seed));
      continue;
    }
    ++found;
    const double err_m = corner_error_px(c->corners_px, sc.corners) / sc.px_per_m;
    const double yaw_err = angle_error(c->yaw_rad, sc.yaw, period) * 180 / kPi;
    worst_m = std::max(worst_m, err_m);
    worst_yaw = std::max(worst_yaw, yaw_err);
    if (err_m < 0.1 && yaw_err < 3.0) {
      ++accurate;
    } else {
      std::printf("  %s seed %llu: corner error %.3f m, yaw error %.1f deg\n", tag.c_str(),
                  static_cast<unsigned long long>(seed), err_m, yaw_err);
      dump(sc, tag + "_far_" + std::to_string(seed), c);
      if (std::getenv("DROP_BOX_TEST_VERBOSE") != nullptr) {
        for (const DropBoxCandidate& v : finder.verified())
          std::printf("    candidate score %.3f size %.3f x %.3f error %.3f m\n", v.score,
                      v.size_x_m, v.size_y_m,
                      corner_error_px(v.corners_px, sc.corners) / sc.px_per_m);
      }
    }
    EXPECT_LT(err_m, demand.max_error_m) << tag << " seed " << seed;
    EXPECT_LT(yaw_err, demand.max_yaw_deg) << tag << " seed " << seed;
    EXPECT_LT(shoelace(c->corners_px), 0) << "corners counter-clockwise as displayed";
    EXPECT_GE(c->yaw_rad, 0);
    EXPECT_LT(c->yaw_rad, period);
    const double side0 = std::atan2(c->corners_px[1].y - c->corners_px[0].y,
                                    c->corners_px[1].x - c->corners_px[0].x);
    EXPECT_LT(angle_error(side0, c->yaw_rad, period), 1e-9) << "yaw is the first side's direction";
    // Side lengths: corner errors at both ends (a side may be 2 x max_error_m off).
    const double size_tol = 2 * demand.max_error_m;
    if (!square) {  // side 0 is an x side
      EXPECT_NEAR(c->size_x_m, sc.size_x_m, size_tol) << tag << " seed " << seed;
      EXPECT_NEAR(c->size_y_m, sc.size_y_m, size_tol) << tag << " seed " << seed;
    } else {
      EXPECT_NEAR(std::max(c->size_x_m, c->size_y_m), std::max(sc.size_x_m, sc.size_y_m), size_tol);
      EXPECT_NEAR(std::min(c->size_x_m, c->size_y_m), std::min(sc.size_x_m, sc.size_y_m), size_tol);
    }
    EXPECT_GE(c->score, params.min_score);
    EXPECT_LE(c->score, 1.0);
    const cv::Point2d mid =
        0.25 * (c->corners_px[0] + c->corners_px[1] + c->corners_px[2] + c->corners_px[3]);
    EXPECT_LT(std::hypot(mid.x - c->centre_px.x, mid.y - c->centre_px.y) / sc.px_per_m, 0.05);
  }
  EXPECT_GE(found, demand.min_found * count) << tag;
  EXPECT_GE(accurate, demand.min_accurate * count) << tag;
  std::printf("[ %s ] found %d of %d, %d within 0.1 m and 3 deg; worst %.3f m, %.1f deg\n",
              tag.c_str(), found, count, accurate, worst_m, worst_yaw);
}

//! With `from_above`, as if seen from 8 m above the image's centre (DropBoxView): the
//! size tests then allow the walls' outer faces.
int count_detections(const DropBoxParams& params, SceneSpec spec, int count, std::uint64_t seed0,
                     const std::string& tag, bool from_above = false) {
  DropBoxFinder finder(params);
  int detections = 0;
  for (int i = 0; i < count; ++i) {
    const std::uint64_t seed = seed0 + static_cast<std::uint64_t>(i);
    spec.px_per_m = px_per_m_for(seed);
    const Scene sc = make_scene(spec, seed);
    std::optional<DropBoxView> view;
    if (from_above) view = DropBoxView{{spec.width / 2.0, spec.height / 2.0}, 0.036};
    const std::optional<DropBoxCandidate> c = finder.find(sc.image, sc.px_per_m, sc.mask, view);
    if (c) {
      ++detections;
      ADD_FAILURE() << tag << " seed " << seed << ": false box at (" << c->centre_px.x << ", "
                    << c->centre_px.y << "), " << c->size_x_m << " x " << c->size_y_m
                    << " m, score " << c->score;
      dump(sc, tag + "_fp_" + std::to_string(seed), c);
    }
  }
  return detections;
}

TEST(DropBoxFinder, FindsSquareBoxInClutter) {
  SceneSpec spec;
  expect_found(DropBoxParams{}, spec, scene_count(), base_seed() + 1000, "square");
}

TEST(DropBoxFinder, FindsTheRimOfWallsSeenAtAnAngle) {
  // The walls facing the camera's nadir show their outer faces outside the rim: the
  // outermost outline there is their foot on the ground, up to 0.15 m off. The view says
  // how wide the faces are; the known size (here exact) decides where neither edge nor
  // colour does. (Without the view 78 of 100 are within 0.1 m, worst 0.16 m; with it 97,
  // the worst a wide shadow beside a far side. A floor, walls and outer faces all of one
  // colour with a shadow beside them can leave no box: 2 of 100.)
  SceneSpec spec;
  spec.parallax = true;
  spec.size_jitter = false;
  Demand d;
  d.min_found = 0.97;
  expect_found(DropBoxParams{}, spec, scene_count(), base_seed() + 8000, "parallax", d);
}

TEST(DropBoxFinder, FindsBoxUnderPaintedLineGrid) {
  // The box lies on a crossing of painted lines (edges meeting its sides).
  SceneSpec spec;
  spec.lines = 4;
  expect_found(DropBoxParams{}, spec, scene_count() / 4, base_seed() + 2000, "lines");
}

TEST(DropBoxFinder, FindsRectangularBoxWithItsXSideFirst) {
  DropBoxParams p;
  p.size_x_m = 1.2;
  p.size_y_m = 0.8;
  SceneSpec spec;
  spec.box_x_m = 1.2;
  spec.box_y_m = 0.8;
  expect_found(p, spec, scene_count() / 2, base_seed() + 3000, "rect");
}

TEST(DropBoxFinder, FindsBoxThatDiffersOnlyInHue) {
  SceneSpec spec;
  spec.isoluminant = true;
  expect_found(DropBoxParams{}, spec, scene_count() / 4, base_seed() + 4000, "hue");
}

TEST(DropBoxFinder, NoFalsePositivesInClutter) {
  SceneSpec spec;
  spec.box = false;
  spec.lines = 3;
  spec.bars = 2;
  spec.disks = 6;
  spec.markings = 3;
  EXPECT_EQ(
      count_detections(DropBoxParams{}, spec, 2 * scene_count(), base_seed() + 5000, "clutter"), 0);
  EXPECT_EQ(count_detections(DropBoxParams{}, spec, scene_count(), base_seed() + 5000,
                             "clutter_view", true),
            0);
}

TEST(DropBoxFinder, PaintedLineGridIsNotABox) {
  // Two pairs of painted lines 1 m apart enclose a perfect 1 m square of edges,
  // but those edges continue past every corner.
  SceneSpec spec;
  spec.box = false;
  spec.grid = true;
  spec.lines = 0;
  EXPECT_EQ(count_detections(DropBoxParams{}, spec, scene_count() / 2, base_seed() + 6000, "grid"),
            0);
  EXPECT_EQ(count_detections(DropBoxParams{}, spec, scene_count() / 2, base_seed() + 6000,
                             "grid_view", true),
            0);
}

TEST(DropBoxFinder, OrangeBarAloneIsNeverABox) {
  SceneSpec spec;
  spec.box = false;
  spec.lines = 0;
  spec.markings = 0;
  spec.disks = 0;
  spec.bars = 3;
  EXPECT_EQ(count_detections(DropBoxParams{}, spec, scene_count() / 2, base_seed() + 7000, "bar"),
            0);
}

TEST(DropBoxFinder, BoxOfTheWrongSizeIsRejected) {
  for (double size : {0.5, 2.0}) {
    SceneSpec spec;
    spec.box_x_m = spec.box_y_m = size;
    spec.size_jitter = false;
    EXPECT_EQ(count_detections(DropBoxParams{}, spec, scene_count() / 4,
                               base_seed() + 8000 + static_cast<std::uint64_t>(size * 100),
                               "size" + std::to_string(size)),
              0)
        << size << " m box";
  }
  // 0.5 m boxes are found with matching parameters (and the density they imply).
  DropBoxParams p;
  p.size_x_m = p.size_y_m = 0.5;
  SceneSpec spec;
  spec.box_x_m = spec.box_y_m = 0.5;
  spec.size_jitter = false;
  Demand twice;  // the caller doubles the density for a box half the size (target_box_px)
  twice.density = 2.0;
  twice.min_found = 0.9;  // (seed 7, 300 scenes: 29 of 30 found)
  twice.min_accurate = 0.9;
  expect_found(p, spec, scene_count() / 10, base_seed() + 8050, "small", twice);
}

TEST(DropBoxFinder, InvalidAreaBordersAreNotEdges) {
  // A box-sized hole without source data: its border is a perfect rectangle in the image.
  DropBoxFinder finder{DropBoxParams{}};
  for (int i = 0; i < 10; ++i) {
    SceneSpec spec;
    spec.box = false;
    spec.invalid_band = false;
    const Scene sc = make_scene(spec, base_seed() + 9000 + static_cast<std::uint64_t>(i));
    cv::Mat image = sc.image.clone(), mask = sc.mask.clone();
    const Quad hole = rectangle(cv::Point2d(300, 200), 0.3 * i, spec.px_per_m, spec.px_per_m);
    std::vector<cv::Point> poly;
    for (const cv::Point2d& c : hole)
      poly.emplace_back(static_cast<int>(std::lround(c.x)), static_cast<int>(std::lround(c.y)));
    cv::fillConvexPoly(image, poly, cv::Scalar(0, 0, 0));
    cv::fillConvexPoly(mask, poly, cv::Scalar(0));
    EXPECT_FALSE(finder.find(image, spec.px_per_m, mask).has_value()) << i;
    // Without the mask the hole is a dark square on sand: found.
    EXPECT_TRUE(finder.find(image, spec.px_per_m).has_value()) << i;
  }
}

TEST(DropBoxFinder, IsDeterministic) {
  SceneSpec spec;
  spec.px_per_m = 50;
  const Scene sc = make_scene(spec, 42);
  DropBoxFinder a{DropBoxParams{}}, b{DropBoxParams{}};
  const auto r1 = a.find(sc.image, sc.px_per_m, sc.mask);
  const auto r2 = a.find(sc.image, sc.px_per_m, sc.mask);
  const auto r3 = b.find(sc.image.clone(), sc.px_per_m, sc.mask.clone());
  ASSERT_TRUE(r1 && r2 && r3);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(r1->corners_px[i], r2->corners_px[i]);
    EXPECT_EQ(r1->corners_px[i], r3->corners_px[i]);
  }
  EXPECT_EQ(r1->score, r2->score);
  EXPECT_EQ(r1->yaw_rad, r3->yaw_rad);
  // With more pairs than max_pairs the sample is seeded, reset on every call.
  DropBoxParams few;
  few.max_pairs = 5;
  DropBoxFinder c{few};
  const auto s1 = c.find(sc.image, sc.px_per_m, sc.mask);
  ASSERT_GT(c.stats().pairs, 5);
  const auto s2 = c.find(sc.image, sc.px_per_m, sc.mask);
  ASSERT_EQ(s1.has_value(), s2.has_value());
  if (s1) {
    EXPECT_EQ(s1->corners_px[0], s2->corners_px[0]);
  }
}

TEST(DropBoxFinder, GreyImageWorks) {
  // The luminance image loses the edges of walls that differ from the sand mostly in hue
  // (the palette's yellow), and in grey the box's own shadow cannot be told from a darker
  // wall (the shadow test needs hue; it is off in grey): here without that shadow, and less
  // is demanded (measured: 92 of 100 found, 80 within 0.1 m, worst 0.16 m).
  SceneSpec spec;
  spec.shadow = false;
  Demand grey;
  grey.grey = true;
  grey.min_found = 0.85;
  grey.min_accurate = 0.7;
  grey.max_error_m = 0.2;
  expect_found(DropBoxParams{}, spec, scene_count() / 5, base_seed() + 9500, "grey", grey);
}

TEST(DropBoxFinder, MalformedInputIsRefusedWithoutCrashing) {
  DropBoxFinder finder{DropBoxParams{}};
  const cv::Mat rgb(100, 100, CV_8UC3, kSand);
  EXPECT_FALSE(finder.find(cv::Mat(), 50).has_value());
  EXPECT_FALSE(finder.find(cv::Mat(2, 2, CV_8UC3, kSand), 50).has_value());
  EXPECT_FALSE(finder.find(rgb, 50).has_value());  // blank
  EXPECT_FALSE(finder.find(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), 50).has_value());
  EXPECT_FALSE(finder.find(rgb, 1.0).has_value());  // box of 1 px
  EXPECT_FALSE(finder.find(rgb, 1e6).has_value());  // box larger than the image
  EXPECT_THROW(finder.find(cv::Mat(100, 100, CV_32FC3), 50), std::invalid_argument);
  EXPECT_THROW(finder.find(cv::Mat(100, 100, CV_8UC4), 50), std::invalid_argument);
  EXPECT_THROW(finder.find(cv::Mat(100, 100, CV_16UC1), 50), std::invalid_argument);
  EXPECT_THROW(finder.find(rgb, 0.0), std::invalid_argument);
  EXPECT_THROW(finder.find(rgb, -3.0), std::invalid_argument);
  EXPECT_THROW(finder.find(rgb, std::nan("")), std::invalid_argument);
  EXPECT_THROW(finder.find(rgb, std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(finder.find(rgb, 50, cv::Mat(99, 100, CV_8UC1)), std::invalid_argument);
  EXPECT_THROW(finder.find(rgb, 50, cv::Mat(100, 100, CV_32FC1)), std::invalid_argument);
  EXPECT_THROW(finder.find(rgb, 50, {}, DropBoxView{{std::nan(""), 0}, 0.03}),
               std::invalid_argument);
  EXPECT_THROW(finder.find(rgb, 50, {}, DropBoxView{{0, 0}, 1.0}), std::invalid_argument);
  EXPECT_THROW(finder.find(rgb, 50, {}, DropBoxView{{0, 0}, -0.1}), std::invalid_argument);
  EXPECT_FALSE(finder.find(rgb, 50, {}, DropBoxView{{-1e4, 3e4}, 0.5}).has_value());
  // A random image and an all-invalid mask do not crash.
  cv::Mat noise(120, 160, CV_8UC3);
  cv::RNG(3).fill(noise, cv::RNG::UNIFORM, 0, 256);
  (void)finder.find(noise, 20);
  EXPECT_FALSE(finder.find(noise, 20, cv::Mat(120, 160, CV_8UC1, cv::Scalar(0))).has_value());
  DropBoxParams bad;
  bad.size_x_m = -1;
  EXPECT_THROW(DropBoxFinder{bad}, std::invalid_argument);
  bad = DropBoxParams{};
  bad.canny_low = 200;
  EXPECT_THROW(DropBoxFinder{bad}, std::invalid_argument);
}

std::string repository_file(const std::string& rel) {
  return std::string(HILRIG_TEST_SOURCE_DIR) + "/" + rel;
}

TEST(DropBoxParams, RepositoryFileHoldsTheDefaults) {
  const DropBoxParams p = autonomy::perception::load_drop_box_params(
      ParameterNode::load_file(repository_file("models/autonomy/drop_box.yaml")));
  const DropBoxParams d;
  EXPECT_EQ(p.size_x_m, d.size_x_m);
  EXPECT_EQ(p.size_y_m, d.size_y_m);
  EXPECT_EQ(p.target_box_px, d.target_box_px);
  EXPECT_EQ(p.size_tolerance, d.size_tolerance);
  EXPECT_EQ(p.aspect_tolerance, d.aspect_tolerance);
  EXPECT_EQ(p.perpendicular_tolerance_deg, d.perpendicular_tolerance_deg);
  EXPECT_EQ(p.corner_angle_tolerance_deg, d.corner_angle_tolerance_deg);
  EXPECT_EQ(p.min_box_px, d.min_box_px);
  EXPECT_EQ(p.blur_sigma_px, d.blur_sigma_px);
  EXPECT_EQ(p.canny_low, d.canny_low);
  EXPECT_EQ(p.canny_high, d.canny_high);
  EXPECT_EQ(p.mask_border_px, d.mask_border_px);
  EXPECT_EQ(p.orientation_tolerance_deg, d.orientation_tolerance_deg);
  EXPECT_EQ(p.hough_threshold_share, d.hough_threshold_share);
  EXPECT_EQ(p.min_segment_share, d.min_segment_share);
  EXPECT_EQ(p.max_line_gap_px, d.max_line_gap_px);
  EXPECT_EQ(p.max_segments, d.max_segments);
  EXPECT_EQ(p.orientation_bin_deg, d.orientation_bin_deg);
  EXPECT_EQ(p.max_corner_gap_share, d.max_corner_gap_share);
  EXPECT_EQ(p.max_corner_overshoot_share, d.max_corner_overshoot_share);
  EXPECT_EQ(p.max_pairs, d.max_pairs);
  EXPECT_EQ(p.seed, d.seed);
  EXPECT_EQ(p.corner_margin_px, d.corner_margin_px);
  EXPECT_EQ(p.near_side_band_px, d.near_side_band_px);
  EXPECT_EQ(p.far_side_extra_band_px, d.far_side_extra_band_px);
  EXPECT_EQ(p.verify_band_px, d.verify_band_px);
  EXPECT_EQ(p.max_refit_shift_px, d.max_refit_shift_px);
  EXPECT_EQ(p.min_side_support, d.min_side_support);
  EXPECT_EQ(p.min_score, d.min_score);
  EXPECT_EQ(p.min_visible_share, d.min_visible_share);
  EXPECT_EQ(p.extension_start_share, d.extension_start_share);
  EXPECT_EQ(p.extension_end_share, d.extension_end_share);
  EXPECT_EQ(p.max_extension_support, d.max_extension_support);
  EXPECT_EQ(p.max_extended_ends, d.max_extended_ends);
  EXPECT_EQ(p.nested_score_margin, d.nested_score_margin);
  EXPECT_EQ(p.shadow_probe_px, d.shadow_probe_px);
  EXPECT_EQ(p.shadow_min_ratio, d.shadow_min_ratio);
  EXPECT_EQ(p.shadow_max_ratio, d.shadow_max_ratio);
  EXPECT_EQ(p.shadow_max_spread, d.shadow_max_spread);
  EXPECT_EQ(p.strip_max_difference, d.strip_max_difference);
  EXPECT_EQ(p.wall_face_tolerance_px, d.wall_face_tolerance_px);
  EXPECT_EQ(p.face_edge_margin_px, d.face_edge_margin_px);
  EXPECT_EQ(p.face_probe_px, d.face_probe_px);
  EXPECT_EQ(p.face_min_contrast, d.face_min_contrast);
  EXPECT_EQ(p.face_contrast_ratio, d.face_contrast_ratio);
  EXPECT_EQ(p.face_evidence_share, d.face_evidence_share);
}

std::string read_text(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  std::string s;
  if (f == nullptr) return s;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  std::fclose(f);
  return s;
}

//! Replaces the value of `key` in the first line that defines it.
std::string with_value(std::string text, const std::string& key, const std::string& value) {
  const std::size_t k = text.find(key + ": {value: ");
  EXPECT_NE(k, std::string::npos) << key;
  const std::size_t v = k + key.size() + 10;
  const std::size_t end = text.find(',', v);
  return text.replace(v, end - v, value);
}

TEST(DropBoxParams, OutOfRangeValueNamesFileLineAndKey) {
  const std::string text = read_text(repository_file("models/autonomy/drop_box.yaml"));
  ASSERT_FALSE(text.empty());
  struct Case {
    const char* key;
    const char* value;
  };
  for (const Case& c :
       {Case{"size_x_m", "25"}, Case{"canny_high", "0"}, Case{"min_side_support", "1.5"},
        Case{"max_segments", "2.5"}, Case{"max_extended_ends", "9"}}) {
    try {
      (void)autonomy::perception::load_drop_box_params(
          ParameterNode::load_text(with_value(text, c.key, c.value), "drop_box.yaml"));
      ADD_FAILURE() << c.key << " = " << c.value << " accepted";
    } catch (const ParameterError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("drop_box.yaml:"), std::string::npos) << what;
      EXPECT_NE(what.find(c.key), std::string::npos) << what;
    }
  }
  // A typo in a key is refused too.
  std::string typo = text;
  typo.replace(typo.find("canny_low:"), 10, "cany_low:");
  EXPECT_THROW((void)autonomy::perception::load_drop_box_params(
                   ParameterNode::load_text(typo, "drop_box.yaml")),
               ParameterError);
  // canny_low above canny_high names canny_low.
  try {
    (void)autonomy::perception::load_drop_box_params(
        ParameterNode::load_text(with_value(text, "canny_low", "100"), "drop_box.yaml"));
    ADD_FAILURE() << "canny_low > canny_high accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("canny_low"), std::string::npos) << e.what();
  }
}

}  // namespace
