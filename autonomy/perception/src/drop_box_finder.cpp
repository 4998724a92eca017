#include "autonomy/perception/drop_box_finder.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::perception {

namespace {

constexpr double kPi = M_PI;
constexpr double kDegToRad = kPi / 180.0;
constexpr std::uint8_t kNoEdge = 255;  // direction map: no edge pixel here

//! A line through `p` with unit direction `t`.
struct Line {
  cv::Point2d p;
  cv::Point2d t;
};

cv::Point2d perp(const cv::Point2d& t) {
  return {-t.y, t.x};
}
double cross(const cv::Point2d& a, const cv::Point2d& b) {
  return a.x * b.y - a.y * b.x;
}
cv::Point2d unit(const cv::Point2d& v) {
  return v * (1.0 / std::hypot(v.x, v.y));
}

bool intersect(const Line& a, const Line& b, cv::Point2d& out) {
  const double den = cross(a.t, b.t);
  if (std::abs(den) < 1e-9) return false;
  out = a.p + a.t * (cross(b.p - a.p, b.t) / den);
  return true;
}

//! Angle of the normal of a side with direction `t`, in whole degrees mod 180.
int normal_deg(const cv::Point2d& t) {
  const cv::Point2d n = perp(t);
  return static_cast<int>(
             std::lround(cv::fastAtan2(static_cast<float>(n.y), static_cast<float>(n.x)))) %
         180;
}

int angle_diff_deg(int a, int b) {
  const int d = std::abs(a - b) % 180;
  return std::min(d, 180 - d);
}

//! Oriented-edge look-ups on the maps of one call.
class EdgeMaps {
 public:
  EdgeMaps(const cv::Mat& direction, const cv::Mat& valid, const cv::Mat& magnitude, int tol_deg)
      : direction_(direction), valid_(valid), magnitude_(magnitude), tol_deg_(tol_deg) {}

  bool valid(const cv::Point2d& p) const {
    const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
    return x >= 0 && y >= 0 && x < valid_.cols && y < valid_.rows && valid_.at<uchar>(y, x) != 0;
  }
  bool edge(int x, int y, int normal) const {
    if (x < 0 || y < 0 || x >= direction_.cols || y >= direction_.rows) return false;
    const std::uint8_t d = direction_.at<std::uint8_t>(y, x);
    return d != kNoEdge && angle_diff_deg(d, normal) <= tol_deg_;
  }
  //! The matching edge pixels on the 4-connected pixel path across a side at `base`, from
  //! -h to +h along its unit normal `n`, with their offsets along `n` [px]. (A path along
  //! the rounded normal would step past a diagonal edge chain on every other sample.)
  void across(const cv::Point2d& base, const cv::Point2d& n, double h, int normal,
              std::vector<std::pair<double, cv::Point>>& hits) const {
    hits.clear();
    const cv::Point2d a = base - h * n, b = base + h * n;
    cv::LineIterator it(direction_.size(), cv::Point(cvRound(a.x), cvRound(a.y)),
                        cv::Point(cvRound(b.x), cvRound(b.y)), 4);
    for (int i = 0; i < it.count; ++i, ++it) {
      const cv::Point q = it.pos();
      const double o = (cv::Point2d(q.x, q.y) - base).dot(n);
      if (std::abs(o) <= h + 0.5 && edge(q.x, q.y, normal)) hits.emplace_back(o, q);
    }
  }
  //! Gradient magnitude, bilinear, clamped to the image.
  double magnitude(const cv::Point2d& p) const {
    const double x = std::clamp(p.x, 0.0, magnitude_.cols - 1.0);
    const double y = std::clamp(p.y, 0.0, magnitude_.rows - 1.0);
    const int x0 = std::min(static_cast<int>(x), magnitude_.cols - 2);
    const int y0 = std::min(static_cast<int>(y), magnitude_.rows - 2);
    const double fx = x - x0, fy = y - y0;
    const float* r0 = magnitude_.ptr<float>(y0);
    const float* r1 = magnitude_.ptr<float>(y0 + 1);
    return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
           fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
  }

 private:
  const cv::Mat& direction_;
  const cv::Mat& valid_;
  const cv::Mat& magnitude_;
  int tol_deg_;
};

//! Edge support of the lines parallel to a side at integer offsets along its normal.
struct Profile {
  int band = 0;
  int total = 0;             // samples along the side
  int valid = 0;             // of them on valid pixels
  std::vector<int> raw;      // offset -band-1 .. band+1: samples with an edge exactly there
  std::vector<int> support;  // offset -band .. band: samples with an edge within +/- 1 px
};

//! Edge support of a stretch of a line.
struct Support {
  int total = 0;
  int valid = 0;
  int supported = 0;
};

//! A tested rectangle.
struct Candidate {
  std::array<cv::Point2d, 4> corners;  // hypothesis order: side 0 = corners 0 -> 1
  bool x_pair_is_02 = true;            // sides 0 and 2 measure size_x
  double score = 0;
  double area = 0;
  cv::Point2d centre;
};

class Search {
 public:
  //! `view`: where the camera was, if known (it must outlive the search).
  Search(const DropBoxParams& p, const EdgeMaps& maps, DropBoxStats& stats,
         const std::optional<DropBoxView>& view)
      : p_(p), maps_(maps), stats_(stats), view_(view) {}

  //! The line of a Hough segment from its own edge points [px].
  bool refine(const Line& seed, double length, Line& out) const {
    return fit(seed, length, 0, out);
  }

  //! Moves each side of `c` that lies on a wall's foot onto the rim. Between a side's rim
  //! and its foot the wall's face shows, `parallax` x the rim's distance from the nadir
  //! wide: outside the rim on a side facing the nadir, inside it on the others. A found
  //! side is one of the two edges; which one, three things tell:
  //!  - the other edge, where the rim would be if this is the foot, or the foot if this is
  //!    the rim: oriented edge support, if one of them has enough and more than the other;
  //!  - else the colour of the band towards either one against what lies beyond it (the
  //!    face differs from the floor or ground beside it; the other band is floor or
  //!    ground itself, or a shadow on the ground, which does not count);
  //!  - the box's size: of the choices for two opposite sides, the one whose distance is
  //!    nearest the size, each choice against the evidence above costing
  //!    face_evidence_share of it (a faint rim, or a shadow's edge where a rim would be).
  //! A side moved is fitted to its edges there, or put where the parallax says.
  //! `image`: the smoothed bird's-eye image; `size_02_px`: the box's extent across sides 0
  //! and 2 (the length of sides 1 and 3), `size_13_px` across the others. Returns how many
  //! sides moved.
  int onto_rim(Candidate& c, const DropBoxView& view, const cv::Mat& image, const cv::Mat& valid,
               double size_02_px, double size_13_px) const {
    const cv::Point2d centre = 0.25 * (c.corners[0] + c.corners[1] + c.corners[2] + c.corners[3]);
    std::array<Line, 4> lines;
    std::array<double, 4> length{}, shift{}, outward_shift{};  // shift: along perp(t) [px]
    std::array<int, 4> evidence{};  // +1: the foot, -1: the rim, 0: unknown
    std::array<bool, 4> can_move{};
    const double k = view.wall_parallax;
    for (int i = 0; i < 4; ++i) {
      const cv::Point2d a = c.corners[i], b = c.corners[(i + 1) % 4];
      length[i] = std::hypot(b.x - a.x, b.y - a.y);
      lines[i] = Line{a, (b - a) * (1.0 / length[i])};
      const cv::Point2d n = perp(lines[i].t);
      const double out_sign = n.dot(centre - a) > 0 ? -1.0 : 1.0;  // n * out_sign: outward
      // The nadir's distance outside (+) or inside (-) this side; the face's width if this
      // side is the rim, or if it is the foot (its distance from the nadir 1 - parallax
      // times the rim's).
      const double g = out_sign * (view.nadir_px - a).dot(n);
      const double as_rim = k * std::abs(g), as_foot = k * std::abs(g) / (1 - k);
      if (as_rim <= p_.wall_face_tolerance_px) continue;
      // Offsets along n: the foot lies outside the rim on a side facing the nadir.
      const double foot_dir = (g > 0 ? 1.0 : -1.0) * out_sign;
      const double foot_partner = as_rim * foot_dir, rim_partner = -as_foot * foot_dir;
      can_move[i] = true;
      shift[i] = rim_partner;
      outward_shift[i] = rim_partner * out_sign;
      const int band = static_cast<int>(std::ceil(as_foot)) + 1;
      profile(lines[i], length[i], band, profile_);
      if (profile_.valid == 0) continue;
      auto share = [&](double o) {
        const int j = static_cast<int>(std::lround(o)) + band;
        return static_cast<double>(profile_.support[static_cast<std::size_t>(j)]) / profile_.valid;
      };
      const double s_rim = share(rim_partner), s_foot = share(foot_partner);
      // The band towards each partner (clear of both edges' blur) and a strip beyond it.
      const double m = p_.face_edge_margin_px, w = p_.face_probe_px;
      const double dr = -foot_dir, df = foot_dir;
      std::array<double, 3> near_rim{}, far_rim{}, near_foot{}, far_foot{};
      const bool colours =
          strip_colour(image, valid, lines[i], length[i], dr * m, dr * (as_foot - m), near_rim) &&
          strip_colour(image, valid, lines[i], length[i], dr * (as_foot + m),
                       dr * (as_foot + m + w), far_rim) &&
          strip_colour(image, valid, lines[i], length[i], df * m, df * (as_rim - m), near_foot) &&
          strip_colour(image, valid, lines[i], length[i], df * (as_rim + m), df * (as_rim + m + w),
                       far_foot);
      // Outside the side, a band darker than the ground beyond it in the same hue is a
      // shadow, not a face: the edge beyond it is the shadow's.
      const bool rim_outside = dr * out_sign > 0, foot_outside = df * out_sign > 0;
      const bool shadow_rim = colours && rim_outside && is_shadow(near_rim, far_rim, image);
      const bool shadow_foot = colours && foot_outside && is_shadow(near_foot, far_foot, image);
      if (std::max(s_rim, s_foot) >= p_.min_side_support && s_rim != s_foot) {
        evidence[i] = s_rim > s_foot ? (shadow_rim ? 0 : 1) : (shadow_foot ? 0 : -1);
      } else if (colours) {
        double c_rim = 0, c_foot = 0;
        for (int ch = 0; ch < image.channels(); ++ch) {
          c_rim = std::max(c_rim, std::abs(near_rim[ch] - far_rim[ch]));
          c_foot = std::max(c_foot, std::abs(near_foot[ch] - far_foot[ch]));
        }
        if (shadow_rim) c_rim = 0;
        if (shadow_foot) c_foot = 0;
        if (c_rim >= p_.face_min_contrast && c_rim >= p_.face_contrast_ratio * c_foot)
          evidence[i] = 1;
        else if (c_foot >= p_.face_min_contrast && c_foot >= p_.face_contrast_ratio * c_rim)
          evidence[i] = -1;
      }
    }
    // Per pair of opposite sides, the choice nearest the size, evidence weighed in.
    std::array<bool, 4> move{};
    for (int i : {0, 1}) {
      const int j = i + 2;
      const double size = i == 0 ? size_02_px : size_13_px;
      const double extent = 0.5 * (length[(i + 1) % 4] + length[(i + 3) % 4]);
      double best = 1e9;
      for (int choice = 0; choice < 4; ++choice) {
        const bool mi = (choice & 1) != 0, mj = (choice & 2) != 0;
        if ((mi && !can_move[i]) || (mj && !can_move[j])) continue;
        const double e = extent + (mi ? outward_shift[i] : 0.0) + (mj ? outward_shift[j] : 0.0);
        double cost = std::abs(e / size - 1);
        for (const auto& [side, moved] : {std::pair{i, mi}, std::pair{j, mj}}) {
          if (evidence[side] != 0 && (evidence[side] > 0) != moved) cost += p_.face_evidence_share;
        }
        if (cost < best - 1e-12) {
          best = cost;
          move[i] = mi;
          move[j] = mj;
        }
      }
    }
    int moved = 0;
    for (int i = 0; i < 4; ++i) {
      if (!move[i]) continue;
      const cv::Point2d n = perp(lines[i].t);
      Line refit;
      if (fit(lines[i], length[i], shift[i], refit, &centre) &&
          std::abs(cross(lines[i].p + shift[i] * n - refit.p, refit.t)) <=
              p_.wall_face_tolerance_px) {
        lines[i] = refit;
      } else {
        lines[i].p += shift[i] * n;
      }
      ++moved;
    }
    if (moved == 0) return 0;
    std::array<cv::Point2d, 4> q;
    if (!corners_of(lines, q)) return 0;
    cv::Point2d centre_out;
    if (!intersect(Line{q[0], unit(q[2] - q[0])}, Line{q[1], unit(q[3] - q[1])}, centre_out))
      return 0;
    c.corners = q;
    c.centre = centre_out;
    return moved;
  }

  void test(const cv::Point2d& corner, cv::Point2d da, cv::Point2d db, double la, double lb,
            bool x_pair_is_02, std::vector<Candidate>& out) const {
    // Make the two side directions exactly perpendicular, splitting the error.
    const double err =
        std::atan2(cross(da, db), da.dot(db)) - (cross(da, db) > 0 ? kPi / 2 : -kPi / 2);
    const double ca = std::cos(err / 2), sa = std::sin(err / 2);
    da = {ca * da.x - sa * da.y, sa * da.x + ca * da.y};
    db = {ca * db.x + sa * db.y, -sa * db.x + ca * db.y};
    const std::array<cv::Point2d, 4> k = {corner, corner + la * da, corner + la * da + lb * db,
                                          corner + lb * db};
    const std::array<Line, 4> sides = {Line{k[0], da}, Line{k[1], db}, Line{k[2], -da},
                                       Line{k[3], -db}};
    const std::array<double, 4> len = {la, lb, la, lb};
    // Far sides first (sides 1 and 2): their place is only known to the size tolerance.
    std::array<std::vector<int>, 4> peaks;
    for (int i : {1, 2, 0, 3}) {
      const bool far = i == 1 || i == 2;
      const double across = i == 1 ? la : lb;
      const int band =
          far ? static_cast<int>(std::ceil(p_.size_tolerance * across + p_.far_side_extra_band_px))
              : static_cast<int>(std::ceil(p_.near_side_band_px));
      profile(sides[i], len[i], band, profile_);
      peaks[i] = find_peaks(profile_, far ? 2 : 1);
      if (peaks[i].empty()) {
        ++stats_.rejected_support;
        return;
      }
    }
    std::array<Line, 4> fitted;
    const cv::Point2d centre = 0.5 * (k[0] + k[2]);
    for (int i : {0, 3}) {
      if (!fit(sides[i], len[i], peaks[i][0], fitted[i], &centre)) {
        ++stats_.rejected_fit;
        return;
      }
    }
    for (int o1 : peaks[1]) {
      if (!fit(sides[1], len[1], o1, fitted[1], &centre)) continue;
      for (int o2 : peaks[2]) {
        if (!fit(sides[2], len[2], o2, fitted[2], &centre)) continue;
        finish(fitted, la, lb, x_pair_is_02, out);
      }
    }
  }

 private:
  //! Refits every side between the corners of `lines`, then tests the rectangle.
  void finish(std::array<Line, 4> lines, double la, double lb, bool x_pair_is_02,
              std::vector<Candidate>& out) const {
    std::array<cv::Point2d, 4> c;
    for (int pass = 0; pass < 2; ++pass) {
      if (!corners_of(lines, c)) return;
      if (pass == 1) break;
      // Another hypothesis of the same box started here already: it ends the same way.
      if (!starts_.empty()) {
        for (const auto& s : starts_) {
          double worst = 0;
          for (const cv::Point2d& q : c) {
            double d = 1e9;
            for (const cv::Point2d& r : s) d = std::min(d, std::hypot(q.x - r.x, q.y - r.y));
            worst = std::max(worst, d);
          }
          if (worst < 1.0) {
            ++stats_.repeated;
            return;
          }
        }
      }
      starts_.push_back(c);
      const cv::Point2d centre = 0.25 * (c[0] + c[1] + c[2] + c[3]);
      for (int i = 0; i < 4; ++i) {
        const cv::Point2d d = c[(i + 1) % 4] - c[i];
        const double l = std::hypot(d.x, d.y);
        if (l < 2.0) return;
        Line refit;
        if (!fit(Line{c[i], d * (1.0 / l)}, l, 0, refit, &centre)) {
          ++stats_.rejected_fit;
          return;
        }
        lines[i] = refit;
      }
    }
    // Rectangularity: corner angles of the refined sides.
    const double max_cos = std::sin(p_.corner_angle_tolerance_deg * kDegToRad);
    for (int i = 0; i < 4; ++i) {
      if (std::abs(lines[i].t.dot(lines[(i + 1) % 4].t)) > max_cos) {
        ++stats_.rejected_angle;
        return;
      }
    }
    // Size and aspect ratio.
    std::array<double, 4> l;
    for (int i = 0; i < 4; ++i) {
      const cv::Point2d d = c[(i + 1) % 4] - c[i];
      l[i] = std::hypot(d.x, d.y);
    }
    const double a = 0.5 * (l[0] + l[2]), b = 0.5 * (l[1] + l[3]);
    // Seen at an angle, a side facing the nadir may lie on its wall's foot, outside the
    // rim by the face's width: the rim's extent along sides 0 and 2 is then up to the
    // faces of sides 1 and 3 less (and conversely). The size and aspect tests pass if
    // some extent in that range passes them (step 7 of the finder's documentation then
    // tells which side is the rim).
    std::array<double, 4> face{};
    if (view_) {
      const cv::Point2d mid = 0.25 * (c[0] + c[1] + c[2] + c[3]);
      for (int i = 0; i < 4; ++i) {
        cv::Point2d n = perp(unit(c[(i + 1) % 4] - c[i]));
        if (n.dot(mid - c[i]) > 0) n = -n;
        face[i] = view_->wall_parallax * std::max(0.0, (view_->nadir_px - c[i]).dot(n));
      }
    }
    const double fa = face[1] + face[3], fb = face[0] + face[2];
    const double expected = std::max(la, lb) / std::min(la, lb);
    bool size_ok = false;
    constexpr int kSteps = 4;
    for (int ia = 0; ia <= kSteps && !size_ok; ++ia) {
      for (int ib = 0; ib <= kSteps && !size_ok; ++ib) {
        const double a1 = a - fa * ia / kSteps, b1 = b - fb * ib / kSteps;
        const double aspect = std::max(a1, b1) / std::min(a1, b1);
        size_ok = std::abs(a1 / la - 1) <= p_.size_tolerance &&
                  std::abs(b1 / lb - 1) <= p_.size_tolerance &&
                  std::abs(aspect / expected - 1) <= p_.aspect_tolerance;
      }
    }
    if (!size_ok) {
      ++stats_.rejected_size;
      return;
    }
    // Support along the whole perimeter, and no continuation past the corners.
    const double band = p_.verify_band_px;
    Support all;
    int extended = 0;
    for (int i = 0; i < 4; ++i) {
      const Line side{c[i], unit(c[(i + 1) % 4] - c[i])};
      const Support s = support(side, p_.corner_margin_px, l[i] - p_.corner_margin_px, band);
      if (s.valid < p_.min_visible_share * s.total || s.valid == 0 ||
          s.supported < p_.min_side_support * s.valid) {
        ++stats_.rejected_support;
        return;
      }
      all.total += s.total;
      all.valid += s.valid;
      all.supported += s.supported;
      const double e0 = p_.extension_start_share * l[i], e1 = p_.extension_end_share * l[i];
      for (const Support& e :
           {support(side, l[i] + e0, l[i] + e1, band), support(side, -e1, -e0, band)}) {
        if (e.valid >= 3 && e.supported > p_.max_extension_support * e.valid) ++extended;
      }
    }
    if (extended > p_.max_extended_ends) {
      ++stats_.rejected_extension;
      return;
    }
    const double score = static_cast<double>(all.supported) / all.valid;
    if (score < p_.min_score) {
      ++stats_.rejected_support;
      return;
    }
    Candidate cand;
    cand.corners = c;
    cand.x_pair_is_02 = x_pair_is_02;
    cand.score = score;
    cand.area = std::abs(cv::contourArea(std::vector<cv::Point2f>(c.begin(), c.end())));
    if (!intersect(Line{c[0], unit(c[2] - c[0])}, Line{c[1], unit(c[3] - c[1])}, cand.centre))
      return;
    out.push_back(cand);
  }

  //! True if `band` is `beyond` in shade: darker by a ratio in [shadow_min_ratio,
  //! shadow_max_ratio], the same in every channel (colour images only).
  bool is_shadow(const std::array<double, 3>& band, const std::array<double, 3>& beyond,
                 const cv::Mat& image) const {
    if (image.channels() != 3) return false;
    double lo = 1e9, hi = -1e9;
    for (int ch = 0; ch < 3; ++ch) {
      if (beyond[ch] < 20) return false;
      lo = std::min(lo, band[ch] / beyond[ch]);
      hi = std::max(hi, band[ch] / beyond[ch]);
    }
    return lo >= p_.shadow_min_ratio && hi <= p_.shadow_max_ratio &&
           hi - lo <= p_.shadow_max_spread;
  }

  //! Median colour (per channel) of the strip between offsets o0 and o1 along the normal
  //! of `side`, over its middle 70 %; false if too few valid pixels.
  bool strip_colour(const cv::Mat& image, const cv::Mat& valid, const Line& side, double length,
                    double o0, double o1, std::array<double, 3>& colour) const {
    const cv::Point2d n = perp(side.t);
    const int channels = image.channels();
    const double lo = std::min(o0, o1), hi = std::max(o0, o1);
    for (int ch = 0; ch < channels; ++ch) {
      values_.clear();
      for (double s = 0.15 * length; s <= 0.85 * length; s += 1.0) {
        for (double o = lo; o <= hi + 1e-9; o += 1.0) {
          const cv::Point2d q = side.p + s * side.t + o * n;
          const int x = static_cast<int>(std::lround(q.x)), y = static_cast<int>(std::lround(q.y));
          if (x < 0 || y < 0 || x >= image.cols || y >= image.rows || valid.at<uchar>(y, x) == 0)
            continue;
          values_.push_back(image.ptr<uchar>(y)[x * channels + ch]);
        }
      }
      if (values_.size() < 10) return false;
      std::nth_element(values_.begin(), values_.begin() + static_cast<long>(values_.size() / 2),
                       values_.end());
      colour[static_cast<std::size_t>(ch)] = values_[values_.size() / 2];
    }
    return true;
  }

  static bool corners_of(const std::array<Line, 4>& lines, std::array<cv::Point2d, 4>& c) {
    for (int i = 0; i < 4; ++i) {
      if (!intersect(lines[(i + 3) % 4], lines[i], c[i])) return false;
    }
    return true;
  }

  void profile(const Line& side, double length, int band, Profile& out) const {
    out.band = band;
    out.total = out.valid = 0;
    const int w = 2 * band + 3;
    out.raw.assign(w, 0);
    out.support.assign(2 * band + 1, 0);
    const cv::Point2d n = perp(side.t);
    const int nd = normal_deg(side.t);
    for (double s = p_.corner_margin_px; s <= length - p_.corner_margin_px; s += 1.0) {
      ++out.total;
      const cv::Point2d base = side.p + s * side.t;
      if (!maps_.valid(base)) continue;
      ++out.valid;
      hit_.assign(w, 0);
      maps_.across(base, n, band + 1.0, nd, hits_);
      for (const auto& [o, q] : hits_) {
        const int j = static_cast<int>(std::lround(o)) + band + 1;
        if (j >= 0 && j < w) hit_[j] = 1;
      }
      for (int j = 0; j < w; ++j) out.raw[j] += hit_[j];
      for (int j = 0; j < 2 * band + 1; ++j) out.support[j] += hit_[j] | hit_[j + 1] | hit_[j + 2];
    }
  }

  //! Up to `max_peaks` offsets with enough support, at least 3 px apart, strongest first.
  std::vector<int> find_peaks(const Profile& pr, int max_peaks) const {
    std::vector<int> peaks;
    if (pr.valid == 0 || pr.valid < p_.min_visible_share * pr.total) return peaks;
    const double min_count = p_.min_side_support * pr.valid;
    std::vector<int> order(pr.support.size());
    for (std::size_t j = 0; j < order.size(); ++j) order[j] = static_cast<int>(j) - pr.band;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      const int sa = pr.support[a + pr.band], sb = pr.support[b + pr.band];
      return sa != sb ? sa > sb : std::abs(a) < std::abs(b);
    });
    for (int o : order) {
      if (static_cast<int>(peaks.size()) >= max_peaks || pr.support[o + pr.band] < min_count) break;
      bool apart = true;
      for (int q : peaks) apart = apart && std::abs(q - o) >= 3;
      if (!apart) continue;
      // The exact offset: the strongest raw count within the +/- 1 px window.
      int best = o;
      for (int d : {-1, 1}) {
        if (pr.raw[o + d + pr.band + 1] > pr.raw[best + pr.band + 1]) best = o + d;
      }
      peaks.push_back(best);
    }
    return peaks;
  }

  Support support(const Line& side, double s0, double s1, double band) const {
    Support r;
    const cv::Point2d n = perp(side.t);
    const int nd = normal_deg(side.t);
    for (double s = s0; s <= s1; s += 1.0) {
      ++r.total;
      const cv::Point2d base = side.p + s * side.t;
      if (!maps_.valid(base)) continue;
      ++r.valid;
      maps_.across(base, n, band, nd, hits_);
      if (!hits_.empty()) ++r.supported;
    }
    return r;
  }

  //! fit_once, then again around the line found (so that a start a few degrees off does
  //! not mix in a neighbouring parallel edge). `inside`: a point inside the rectangle, then
  //! of two edges within the 1 px window the outer one is taken (the rim, not the floor
  //! edge next to it); if that line moves more than max_refit_shift_px from the start at
  //! either end (it followed a shadow edge), or with nullptr, the nearer one.
  bool fit(const Line& side, double length, double offset, Line& out,
           const cv::Point2d* inside = nullptr) const {
    const cv::Point2d n = perp(side.t);
    for (const cv::Point2d* in : {inside, static_cast<const cv::Point2d*>(nullptr)}) {
      Line first, second;
      if (!fit_once(side, length, offset, first, in)) continue;
      const cv::Point2d start = first.p + (side.p - first.p).dot(first.t) * first.t;
      if (!fit_once(Line{start, first.t}, length, 0, second, in)) continue;
      double shift = 0;
      for (double s : {p_.corner_margin_px, length - p_.corner_margin_px}) {
        const cv::Point2d q = side.p + s * side.t + offset * n;
        shift = std::max(shift, std::abs(cross(q - second.p, second.t)));
      }
      if (shift <= p_.max_refit_shift_px) {
        out = second;
        return true;
      }
      if (in == nullptr) break;
    }
    return false;
  }

  //! Least-squares (Huber) line through the sub-pixel edge points within 1 px of the line
  //! `side` shifted by `offset` along its normal.
  bool fit_once(const Line& side, double length, double offset, Line& out,
                const cv::Point2d* inside) const {
    const cv::Point2d n = perp(side.t);
    const int nd = normal_deg(side.t);
    const int out_sign = inside == nullptr ? 0 : (n.dot(*inside - side.p) > 0 ? -1 : 1);
    pixels_.clear();
    int samples = 0;
    for (double s = p_.corner_margin_px; s <= length - p_.corner_margin_px; s += 1.0) {
      const cv::Point2d base = side.p + s * side.t + offset * n;
      if (!maps_.valid(base)) continue;
      ++samples;
      maps_.across(base, n, 1.0, nd, hits_);
      const std::pair<double, cv::Point>* best = nullptr;
      for (const auto& h : hits_) {
        const double key = out_sign != 0 ? out_sign * h.first : -std::abs(h.first);
        const double best_key =
            best == nullptr ? -1e9
                            : (out_sign != 0 ? out_sign * best->first : -std::abs(best->first));
        if (key > best_key) best = &h;
      }
      if (best != nullptr) pixels_.push_back(best->second);
    }
    std::sort(pixels_.begin(), pixels_.end(), [](const cv::Point& a, const cv::Point& b) {
      return a.y != b.y ? a.y < b.y : a.x < b.x;
    });
    pixels_.erase(std::unique(pixels_.begin(), pixels_.end()), pixels_.end());
    if (pixels_.size() < 6 || static_cast<double>(pixels_.size()) < 0.4 * samples) return false;
    points_.clear();
    for (const cv::Point& q : pixels_) {
      // Parabola through the gradient magnitude across the edge.
      const cv::Point2d c(q.x, q.y);
      const double m0 = maps_.magnitude(c), mm = maps_.magnitude(c - n),
                   mp = maps_.magnitude(c + n);
      const double den = mm - 2 * m0 + mp;
      const double delta = den < 0 ? std::clamp(0.5 * (mm - mp) / den, -0.75, 0.75) : 0.0;
      points_.emplace_back(static_cast<float>(c.x + delta * n.x),
                           static_cast<float>(c.y + delta * n.y));
    }
    cv::Vec4f l;
    cv::fitLine(points_, l, cv::DIST_HUBER, 0, 0.01, 0.01);
    // Once more on the points within 1 px of that line (texture edges next to a weak side).
    std::size_t kept = 0;
    for (const cv::Point2f& q : points_) {
      if (std::abs((q.x - l[2]) * l[1] - (q.y - l[3]) * l[0]) <= 1.0f) points_[kept++] = q;
    }
    if (kept < 6) return false;
    points_.resize(kept);
    cv::fitLine(points_, l, cv::DIST_HUBER, 0, 0.01, 0.01);
    cv::Point2d t(l[0], l[1]);
    if (t.dot(side.t) < 0) t = -t;
    if (std::abs(cross(t, side.t)) > std::sin(p_.perpendicular_tolerance_deg * kDegToRad))
      return false;
    out = Line{cv::Point2d(l[2], l[3]), t};
    return true;
  }

  const DropBoxParams& p_;
  const EdgeMaps& maps_;
  DropBoxStats& stats_;
  const std::optional<DropBoxView>& view_;
  mutable Profile profile_;
  mutable std::vector<std::uint8_t> hit_;
  mutable std::vector<std::array<cv::Point2d, 4>> starts_;  // first corners of each rectangle
  mutable std::vector<std::pair<double, cv::Point>> hits_;
  mutable std::vector<cv::Point> pixels_;
  mutable std::vector<cv::Point2f> points_;
  mutable std::vector<int> values_;
};

//! A Hough segment with its orientation mod pi.
struct Segment {
  cv::Point2d a, b;
  Line line;
  double theta = 0;  // [0, pi)
  double length = 0;
};

//! Where the segment lies along `d` from `corner`: nearest and farthest projection.
void extent(const Segment& s, const cv::Point2d& corner, const cv::Point2d& d, double& near,
            double& far) {
  const double pa = (s.a - corner).dot(d), pb = (s.b - corner).dot(d);
  near = std::min(pa, pb);
  far = std::max(pa, pb);
}

//! Direction from `corner` into the segment (towards its farther end).
cv::Point2d direction_from(const Segment& s, const cv::Point2d& corner) {
  const double pa = (s.a - corner).dot(s.line.t), pb = (s.b - corner).dot(s.line.t);
  return std::abs(pb) >= std::abs(pa) ? (pb >= 0 ? s.line.t : -s.line.t)
                                      : (pa >= 0 ? s.line.t : -s.line.t);
}

double positive_fmod(double x, double period) {
  double r = std::fmod(x, period);
  if (r < 0) r += period;
  if (r >= period) r = 0;
  return r;
}

double side_yaw(const std::array<cv::Point2d, 4>& c) {
  return std::atan2(c[1].y - c[0].y, c[1].x - c[0].x);
}

std::array<cv::Point2d, 4> rotated(const std::array<cv::Point2d, 4>& c, int by) {
  std::array<cv::Point2d, 4> r;
  for (int i = 0; i < 4; ++i) r[i] = c[(i + by) % 4];
  return r;
}

DropBoxCandidate report(const Candidate& cand, bool square, double px_per_m) {
  std::array<cv::Point2d, 4> c = cand.corners;
  bool x02 = cand.x_pair_is_02;
  double shoelace = 0;
  for (int i = 0; i < 4; ++i) shoelace += cross(c[i], c[(i + 1) % 4]);
  if (shoelace > 0) {  // clockwise as displayed: reverse, which swaps even and odd sides
    c = {c[0], c[3], c[2], c[1]};
    x02 = !x02;
  }
  if (square) {
    // The start corner that puts the first side's direction into [0, pi/2).
    int best = 0;
    double best_yaw = 10;
    for (int r = 0; r < 4; ++r) {
      const double y = positive_fmod(side_yaw(rotated(c, r)), 2 * kPi);
      if (y < best_yaw) {
        best_yaw = y;
        best = r;
      }
    }
    c = rotated(c, best);
  } else {
    if (!x02) c = rotated(c, 1);
    const double y = side_yaw(c);
    if (y < 0 || y >= kPi) c = rotated(c, 2);
  }
  DropBoxCandidate out;
  out.corners_px = c;
  out.centre_px = cand.centre;
  out.yaw_rad = positive_fmod(side_yaw(c), square ? kPi / 2 : kPi);
  auto dist = [&](int i, int j) { return std::hypot(c[j].x - c[i].x, c[j].y - c[i].y); };
  out.size_x_m = 0.5 * (dist(0, 1) + dist(2, 3)) / px_per_m;
  out.size_y_m = 0.5 * (dist(1, 2) + dist(3, 0)) / px_per_m;
  out.score = cand.score;
  return out;
}

//! Outward unit normal of side i of `c`.
cv::Point2d outward(const Candidate& c, int i) {
  const cv::Point2d a = c.corners[i], b = c.corners[(i + 1) % 4];
  cv::Point2d n = perp(unit(b - a));
  return n.dot(c.centre - a) > 0 ? -n : n;
}

//! True if `outer` is `inner` plus something on the ground: on some side where `outer`
//! lies beyond `inner`, the band between them is
//!  - a shadow: the ground around `outer` (just outside all its sides), darker by a ratio
//!    in [shadow_min_ratio, shadow_max_ratio], the same in every channel, or
//!  - a strip that runs on past the side's corners (a painted line along the box).
//! Colours are medians along the side.
bool adds_ground(const cv::Mat& image, const cv::Mat& valid, const DropBoxParams& p,
                 const Candidate& outer, const Candidate& inner) {
  const int channels = image.channels();
  auto pixel = [&](const cv::Point2d& q, int ch, int& v) {
    const int x = static_cast<int>(std::lround(q.x)), y = static_cast<int>(std::lround(q.y));
    if (x < 0 || y < 0 || x >= image.cols || y >= image.rows || valid.at<uchar>(y, x) == 0)
      return false;
    v = image.ptr<uchar>(y)[x * channels + ch];
    return true;
  };
  // Median colour along a + s t + o n, s in [s0, s1]; false if too few valid samples.
  std::vector<int> values;
  auto median_colour = [&](const cv::Point2d& a, const cv::Point2d& t, const cv::Point2d& n,
                           double o, double s0, double s1, std::array<double, 3>& colour) {
    for (int ch = 0; ch < channels; ++ch) {
      values.clear();
      for (double s = s0; s <= s1; s += 1.0) {
        int v;
        if (pixel(a + s * t + o * n, ch, v)) values.push_back(v);
      }
      if (values.size() < 5) return false;
      std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2),
                       values.end());
      colour[ch] = values[values.size() / 2];
    }
    return true;
  };
  // The ground around `outer`: median colour in a ring outside all four sides (out to a
  // fifth of the side), robust to a painted line or the box itself along one side.
  std::array<double, 3> ground{};
  bool have_ground = true;
  for (int ch = 0; ch < channels && have_ground; ++ch) {
    values.clear();
    for (int i = 0; i < 4; ++i) {
      const cv::Point2d a = outer.corners[i], b = outer.corners[(i + 1) % 4];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      const cv::Point2d t = (b - a) * (1.0 / len), n = outward(outer, i);
      for (double s = 0.1 * len; s <= 0.9 * len; s += 1.0) {
        for (double o : {0.0, 0.1 * len, 0.2 * len}) {
          int v;
          if (pixel(a + s * t + (p.shadow_probe_px + o) * n, ch, v)) values.push_back(v);
        }
      }
    }
    if (values.size() < 10) {
      have_ground = false;
      break;
    }
    std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2),
                     values.end());
    ground[ch] = values[values.size() / 2];
  }
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d n = outward(outer, i);
    // The side of `inner` facing the same way, and how far inside `outer`'s side it is.
    int j = 0;
    for (int k = 1; k < 4; ++k) {
      if (outward(inner, k).dot(n) > outward(inner, j).dot(n)) j = k;
    }
    if (outward(inner, j).dot(n) < std::cos(p.perpendicular_tolerance_deg * kDegToRad)) continue;
    const cv::Point2d a = outer.corners[i], b = outer.corners[(i + 1) % 4];
    const cv::Point2d mid_inner = 0.5 * (inner.corners[j] + inner.corners[(j + 1) % 4]);
    const double depth = (0.5 * (a + b) - mid_inner).dot(n);
    if (depth < 3.0) continue;
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const cv::Point2d t = (b - a) * (1.0 / len);
    std::array<double, 3> band{}, beyond{};
    if (!median_colour(a, t, n, -0.5 * depth, 0.15 * len, 0.85 * len, band)) continue;
    if (have_ground && channels == 3) {  // in grey a darker wall would look like a shadow
      double lo = 1e9, hi = -1e9;
      bool dark_ground = false;
      for (int ch = 0; ch < channels; ++ch) {
        if (ground[ch] < 20) dark_ground = true;
        lo = std::min(lo, band[ch] / std::max(ground[ch], 1.0));
        hi = std::max(hi, band[ch] / std::max(ground[ch], 1.0));
      }
      if (!dark_ground && lo >= p.shadow_min_ratio && hi <= p.shadow_max_ratio &&
          hi - lo <= p.shadow_max_spread)
        return true;
    }
    const double e0 = p.extension_start_share * len, e1 = p.extension_end_share * len;
    for (const auto& [s0, s1] : {std::pair{-e1, -e0}, std::pair{len + e0, len + e1}}) {
      if (!median_colour(a, t, n, -0.5 * depth, s0, s1, beyond)) continue;
      double diff = 0;
      for (int ch = 0; ch < channels; ++ch) diff = std::max(diff, std::abs(beyond[ch] - band[ch]));
      if (diff <= p.strip_max_difference) return true;
    }
  }
  return false;
}

//! True if `outer` is `inner` with, on some sides that face the camera's nadir, the outer
//! face of that wall added: a band as wide as the parallax predicts for `inner`'s side as
//! the rim (its foot, on the ground, appears that much nearer the nadir). Every other side
//! of the two must coincide. (The sides facing away show their inner faces, inside the rim.)
bool adds_wall_faces(const DropBoxView& view, const DropBoxParams& p, const Candidate& outer,
                     const Candidate& inner) {
  const double tol = p.wall_face_tolerance_px;
  int faces = 0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d n = outward(outer, i);
    int j = 0;
    for (int k = 1; k < 4; ++k) {
      if (outward(inner, k).dot(n) > outward(inner, j).dot(n)) j = k;
    }
    if (outward(inner, j).dot(n) < std::cos(p.perpendicular_tolerance_deg * kDegToRad))
      return false;
    const cv::Point2d mid_outer = 0.5 * (outer.corners[i] + outer.corners[(i + 1) % 4]);
    const cv::Point2d mid_inner = 0.5 * (inner.corners[j] + inner.corners[(j + 1) % 4]);
    const double depth = (mid_outer - mid_inner).dot(n);
    const double nadir_beyond = (view.nadir_px - mid_inner).dot(n);
    const double face = view.wall_parallax * std::max(0.0, nadir_beyond);
    if (std::abs(depth) <= tol) continue;
    if (face <= tol || std::abs(depth - face) > tol) return false;
    ++faces;
  }
  return faces > 0;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("DropBoxParams: " + what);
}

}  // namespace

void validate(const DropBoxParams& p) {
  require(std::isfinite(p.size_x_m) && p.size_x_m > 0, "size_x_m must be > 0");
  require(std::isfinite(p.size_y_m) && p.size_y_m > 0, "size_y_m must be > 0");
  require(p.target_box_px > 0, "target_box_px must be > 0");
  require(p.size_tolerance > 0 && p.size_tolerance < 1, "size_tolerance must be in (0, 1)");
  require(p.aspect_tolerance > 0 && p.aspect_tolerance < 1, "aspect_tolerance must be in (0, 1)");
  require(p.perpendicular_tolerance_deg > 0 && p.perpendicular_tolerance_deg <= 45,
          "perpendicular_tolerance_deg must be in (0, 45]");
  require(p.corner_angle_tolerance_deg > 0 && p.corner_angle_tolerance_deg <= 45,
          "corner_angle_tolerance_deg must be in (0, 45]");
  require(p.min_box_px >= 4, "min_box_px must be >= 4");
  require(p.blur_sigma_px >= 0 && p.blur_sigma_px <= 10, "blur_sigma_px must be in [0, 10]");
  require(p.canny_low > 0 && p.canny_low <= p.canny_high,
          "canny_low must be > 0 and <= canny_high");
  require(p.mask_border_px >= 0 && p.mask_border_px <= 50, "mask_border_px must be in [0, 50]");
  require(p.orientation_tolerance_deg > 0 && p.orientation_tolerance_deg < 90,
          "orientation_tolerance_deg must be in (0, 90)");
  require(p.hough_threshold_share > 0 && p.hough_threshold_share <= 1,
          "hough_threshold_share must be in (0, 1]");
  require(p.min_segment_share > 0 && p.min_segment_share <= 1,
          "min_segment_share must be in (0, 1]");
  require(p.max_line_gap_px >= 0, "max_line_gap_px must be >= 0");
  require(p.max_segments >= 2, "max_segments must be >= 2");
  require(p.orientation_bin_deg > 0 && p.orientation_bin_deg <= 45,
          "orientation_bin_deg must be in (0, 45]");
  require(p.max_corner_gap_share >= 0, "max_corner_gap_share must be >= 0");
  require(p.max_corner_overshoot_share >= 0, "max_corner_overshoot_share must be >= 0");
  require(p.max_pairs >= 1, "max_pairs must be >= 1");
  require(p.corner_margin_px >= 0, "corner_margin_px must be >= 0");
  require(p.near_side_band_px >= 1 && p.near_side_band_px <= 20,
          "near_side_band_px must be in [1, 20]");
  require(p.far_side_extra_band_px >= 0 && p.far_side_extra_band_px <= 20,
          "far_side_extra_band_px must be in [0, 20]");
  require(p.verify_band_px >= 0 && p.verify_band_px <= 10, "verify_band_px must be in [0, 10]");
  require(p.max_refit_shift_px > 0 && p.max_refit_shift_px <= 20,
          "max_refit_shift_px must be in (0, 20]");
  require(p.min_side_support > 0 && p.min_side_support <= 1, "min_side_support must be in (0, 1]");
  require(p.min_score > 0 && p.min_score <= 1, "min_score must be in (0, 1]");
  require(p.min_visible_share > 0 && p.min_visible_share <= 1,
          "min_visible_share must be in (0, 1]");
  require(p.extension_start_share >= 0 && p.extension_start_share < p.extension_end_share,
          "extension_start_share must be >= 0 and < extension_end_share");
  require(p.max_extension_support >= 0 && p.max_extension_support <= 1,
          "max_extension_support must be in [0, 1]");
  require(p.max_extended_ends >= 0 && p.max_extended_ends <= 8,
          "max_extended_ends must be in [0, 8]");
  require(p.nested_score_margin >= 0 && p.nested_score_margin <= 1,
          "nested_score_margin must be in [0, 1]");
  require(p.shadow_probe_px >= 0.5 && p.shadow_probe_px <= 20,
          "shadow_probe_px must be in [0.5, 20]");
  require(p.shadow_min_ratio >= 0 && p.shadow_min_ratio <= p.shadow_max_ratio &&
              p.shadow_max_ratio <= 1,
          "shadow ratios must satisfy 0 <= shadow_min_ratio <= shadow_max_ratio <= 1");
  require(p.shadow_max_spread >= 0 && p.shadow_max_spread <= 1,
          "shadow_max_spread must be in [0, 1]");
  require(p.strip_max_difference >= 0 && p.strip_max_difference <= 255,
          "strip_max_difference must be in [0, 255]");
  require(p.wall_face_tolerance_px > 0 && p.wall_face_tolerance_px <= 20,
          "wall_face_tolerance_px must be in (0, 20]");
  require(p.face_edge_margin_px >= 0 && p.face_edge_margin_px <= 10,
          "face_edge_margin_px must be in [0, 10]");
  require(p.face_probe_px >= 1 && p.face_probe_px <= 20, "face_probe_px must be in [1, 20]");
  require(p.face_min_contrast >= 0 && p.face_min_contrast <= 255,
          "face_min_contrast must be in [0, 255]");
  require(p.face_contrast_ratio >= 1 && p.face_contrast_ratio <= 100,
          "face_contrast_ratio must be in [1, 100]");
  require(p.face_evidence_share >= 0 && p.face_evidence_share <= 1,
          "face_evidence_share must be in [0, 1]");
}

DropBoxFinder::DropBoxFinder(DropBoxParams params) : params_(params) {
  validate(params_);
}

std::optional<DropBoxCandidate> DropBoxFinder::find(const cv::Mat& birds_eye, double px_per_m,
                                                    const cv::Mat& valid_mask,
                                                    const std::optional<DropBoxView>& view) {
  stats_ = DropBoxStats{};
  segments_.clear();
  verified_.clear();
  if (!std::isfinite(px_per_m) || px_per_m <= 0)
    throw std::invalid_argument("DropBoxFinder::find: px_per_m must be finite and > 0, got " +
                                std::to_string(px_per_m));
  if (birds_eye.empty()) return std::nullopt;
  if (birds_eye.type() != CV_8UC3 && birds_eye.type() != CV_8UC1)
    throw std::invalid_argument("DropBoxFinder::find: image must be CV_8UC3 or CV_8UC1");
  if (!valid_mask.empty() &&
      (valid_mask.type() != CV_8UC1 || valid_mask.size() != birds_eye.size()))
    throw std::invalid_argument(
        "DropBoxFinder::find: valid_mask must be CV_8UC1 of the image's size");
  if (view && !(std::isfinite(view->nadir_px.x) && std::isfinite(view->nadir_px.y) &&
                view->wall_parallax >= 0 && view->wall_parallax < 1))
    throw std::invalid_argument(
        "DropBoxFinder::find: view needs a finite nadir_px and wall_parallax in [0, 1)");
  const DropBoxParams& p = params_;
  const double lmin = std::min(p.size_x_m, p.size_y_m) * px_per_m;
  const double lmax = std::max(p.size_x_m, p.size_y_m) * px_per_m;
  if (birds_eye.rows < 8 || birds_eye.cols < 8 || lmin < p.min_box_px ||
      lmax * (1 - p.size_tolerance) > std::hypot(birds_eye.cols, birds_eye.rows))
    return std::nullopt;

  // Colour gradient (per pixel the channel with the largest gradient, as Canny does).
  if (p.blur_sigma_px > 0)
    cv::GaussianBlur(birds_eye, blurred_, cv::Size(), p.blur_sigma_px);
  else
    blurred_ = birds_eye;
  cv::Sobel(blurred_, dx_, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
  cv::Sobel(blurred_, dy_, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
  cv::Canny(dx_, dy_, edges_, p.canny_low, p.canny_high, true);
  if (valid_mask.empty()) {
    valid_ = cv::Mat(birds_eye.size(), CV_8UC1, cv::Scalar(255));
  } else {
    cv::compare(valid_mask, 0, valid_, cv::CMP_NE);
    const int r = static_cast<int>(std::ceil(p.mask_border_px));
    if (r > 0)
      cv::erode(valid_, valid_,
                cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
    edges_.setTo(0, valid_ == 0);
  }
  const int channels = birds_eye.channels();
  magnitude_.create(birds_eye.size(), CV_32FC1);
  direction_.create(birds_eye.size(), CV_8UC1);
  for (int y = 0; y < birds_eye.rows; ++y) {
    const short* gx = dx_.ptr<short>(y);
    const short* gy = dy_.ptr<short>(y);
    const uchar* e = edges_.ptr<uchar>(y);
    float* m = magnitude_.ptr<float>(y);
    uchar* d = direction_.ptr<uchar>(y);
    for (int x = 0; x < birds_eye.cols; ++x) {
      int best = 0, best_m2 = -1;
      for (int c = 0; c < channels; ++c) {
        const int i = x * channels + c;
        const int m2 = gx[i] * gx[i] + gy[i] * gy[i];
        if (m2 > best_m2) {
          best_m2 = m2;
          best = i;
        }
      }
      m[x] = std::sqrt(static_cast<float>(best_m2));
      d[x] = kNoEdge;
      if (e[x] != 0) {
        ++stats_.edge_pixels;
        const int deg = static_cast<int>(std::lround(cv::fastAtan2(gy[best], gx[best])));
        d[x] = static_cast<uchar>(deg % 180);
      }
    }
  }

  // Hough segments, longest first, in a hash table keyed on orientation mod pi.
  const int threshold = std::max(5, static_cast<int>(std::lround(p.hough_threshold_share * lmin)));
  cv::HoughLinesP(edges_, segments_, 1, kPi / 180, threshold,
                  std::max(5.0, p.min_segment_share * lmin), p.max_line_gap_px);
  std::vector<Segment> segs;
  for (const cv::Vec4i& v : segments_) {
    Segment s;
    s.a = cv::Point2d(v[0], v[1]);
    s.b = cv::Point2d(v[2], v[3]);
    s.length = std::hypot(s.b.x - s.a.x, s.b.y - s.a.y);
    if (s.length < 1) continue;
    s.line = Line{s.a, unit(s.b - s.a)};
    s.theta = positive_fmod(std::atan2(s.line.t.y, s.line.t.x), kPi);
    segs.push_back(s);
  }
  std::stable_sort(segs.begin(), segs.end(),
                   [](const Segment& a, const Segment& b) { return a.length > b.length; });
  if (static_cast<int>(segs.size()) > p.max_segments) segs.resize(p.max_segments);
  stats_.segments = static_cast<int>(segs.size());
  const int nbins = std::max(1, static_cast<int>(std::lround(180.0 / p.orientation_bin_deg)));
  auto bin_of = [&](double theta) {
    return std::min(nbins - 1, static_cast<int>(positive_fmod(theta, kPi) / kPi * nbins));
  };
  std::vector<std::vector<int>> table(nbins);
  for (std::size_t i = 0; i < segs.size(); ++i) table[bin_of(segs[i].theta)].push_back(int(i));

  // Perpendicular pairs whose corner is near both segments.
  const double tol = p.perpendicular_tolerance_deg * kDegToRad;
  const double overshoot = std::max(2.0, p.max_corner_overshoot_share * lmin);
  const double gap = p.max_corner_gap_share * lmax + 2.0;
  const double longest = lmax * (1 + p.size_tolerance) + 2.0;
  struct Pair {
    int i, j;
    cv::Point2d corner;
  };
  std::vector<Pair> pairs;
  const int span = std::min(nbins, static_cast<int>(std::ceil(2 * tol / kPi * nbins)) + 2);
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const double target = segs[i].theta + kPi / 2;
    const int b0 = bin_of(target - tol);
    for (int k = 0; k < span; ++k) {
      for (int j : table[(b0 + k) % nbins]) {
        if (j <= static_cast<int>(i)) continue;
        const double d = positive_fmod(segs[j].theta - target + kPi / 2, kPi) - kPi / 2;
        if (std::abs(d) > tol) continue;
        cv::Point2d corner;
        if (!intersect(segs[i].line, segs[j].line, corner)) continue;
        bool ok = true;
        for (int s : {static_cast<int>(i), j}) {
          double n0, n1;
          extent(segs[s], corner, direction_from(segs[s], corner), n0, n1);
          ok = ok && n0 >= -overshoot && n0 <= gap && n1 <= longest;
        }
        if (ok) pairs.push_back(Pair{static_cast<int>(i), j, corner});
      }
    }
  }
  stats_.pairs = static_cast<int>(pairs.size());
  // RANSAC-like: all pairs if few, else a seeded random sample of them.
  std::size_t count = pairs.size();
  if (count > static_cast<std::size_t>(p.max_pairs)) {
    cv::RNG rng(p.seed);
    count = static_cast<std::size_t>(p.max_pairs);
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t r =
          k + static_cast<std::size_t>(rng.uniform(0, static_cast<int>(pairs.size() - k)));
      std::swap(pairs[k], pairs[r]);
    }
  }

  const bool square =
      std::max(p.size_x_m, p.size_y_m) / std::min(p.size_x_m, p.size_y_m) - 1 <= p.aspect_tolerance;
  const EdgeMaps maps(direction_, valid_, magnitude_,
                      static_cast<int>(std::lround(p.orientation_tolerance_deg)));
  const Search search(p, maps, stats_, view);
  std::vector<Candidate> candidates;
  std::unordered_set<std::uint64_t> seen;
  const double sx = p.size_x_m * px_per_m, sy = p.size_y_m * px_per_m;
  // Each segment's line refined on its own edge points, once (0: not yet, 1: ok, -1: failed).
  std::vector<int> refined(segs.size(), 0);
  auto refine = [&](int i) {
    if (refined[i] == 0) {
      Line l;
      refined[i] = search.refine(segs[i].line, segs[i].length, l) ? 1 : -1;
      if (refined[i] == 1)
        segs[i].line = Line{segs[i].a + (l.p - segs[i].a).dot(perp(l.t)) * perp(l.t),
                            l.t.dot(segs[i].line.t) < 0 ? -l.t : l.t};
    }
    return refined[i] == 1;
  };
  for (std::size_t k = 0; k < count; ++k) {
    Pair& pr = pairs[k];
    if (!refine(pr.i) || !refine(pr.j)) continue;
    const Segment& a = segs[pr.i];
    const Segment& b = segs[pr.j];
    if (!intersect(a.line, b.line, pr.corner)) continue;
    const cv::Point2d da = direction_from(a, pr.corner), db = direction_from(b, pr.corner);
    for (int assignment = 0; assignment < (square ? 1 : 2); ++assignment) {
      const double la = assignment == 0 ? sx : sy, lb = assignment == 0 ? sy : sx;
      double n0, n1a, n1b;
      extent(a, pr.corner, da, n0, n1a);
      extent(b, pr.corner, db, n0, n1b);
      if (n1a > la * (1 + p.size_tolerance) + 2 || n1b > lb * (1 + p.size_tolerance) + 2) continue;
      const auto q = [](double v, double cell) {
        return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / cell)) &
                                          0xFFFFF);
      };
      const double angle = positive_fmod(std::atan2(da.y, da.x), 2 * kPi) / kDegToRad;
      const std::uint64_t key = q(pr.corner.x, 3) | q(pr.corner.y, 3) << 20 | q(angle, 4) << 40 |
                                std::uint64_t{cross(da, db) > 0} << 50 |
                                std::uint64_t(assignment) << 51;
      if (!seen.insert(key).second) continue;
      ++stats_.hypotheses;
      search.test(pr.corner, da, db, la, lb, assignment == 0, candidates);
    }
  }
  stats_.verified = static_cast<int>(candidates.size());
  for (const Candidate& c : candidates) verified_.push_back(report(c, square, px_per_m));
  if (candidates.empty()) return std::nullopt;

  // The best score, then among the candidates overlapping it and nearly as good, the
  // outermost: the outline of an open box is its outermost rectangle (the floor and the
  // inner walls lie inside it), unless that rectangle only adds the box's shadow.
  std::size_t best = 0;
  for (std::size_t i = 1; i < candidates.size(); ++i) {
    if (candidates[i].score > candidates[best].score) best = i;
  }
  auto inside = [](const Candidate& c, const cv::Point2d& q) {
    const std::vector<cv::Point2f> poly(c.corners.begin(), c.corners.end());
    return cv::pointPolygonTest(poly, cv::Point2f(q), false) > 0;
  };
  auto same = [](const Candidate& a, const Candidate& b) {
    for (int i = 0; i < 4; ++i) {
      double d = 1e9;
      for (int j = 0; j < 4; ++j) {
        const cv::Point2d e = a.corners[i] - b.corners[j];
        d = std::min(d, std::hypot(e.x, e.y));
      }
      if (d > 1.5) return false;
    }
    return true;
  };
  std::vector<std::size_t> rivals;  // distinct rectangles, the best-scoring copy of each
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Candidate& c = candidates[i];
    if (c.score < candidates[best].score - p.nested_score_margin) continue;
    if (i != best && !inside(c, candidates[best].centre) && !inside(candidates[best], c.centre))
      continue;
    bool duplicate = false;
    for (std::size_t& r : rivals) {
      if (!same(candidates[r], c)) continue;
      duplicate = true;
      if (c.score > candidates[r].score) r = i;
      break;
    }
    if (!duplicate) rivals.push_back(i);
  }
  // Out: a candidate that is a smaller one inside it plus a band of shadow or a strip of
  // ground, or plus the outer faces of the walls that face the camera; of the rest, the
  // largest.
  std::vector<std::size_t> pool;
  for (std::size_t i : rivals) {
    bool out = false;
    for (std::size_t j : rivals) {
      if (j != i && candidates[j].area < candidates[i].area &&
          inside(candidates[i], candidates[j].centre) &&
          ((view && adds_wall_faces(*view, p, candidates[i], candidates[j])) ||
           adds_ground(birds_eye, valid_, p, candidates[i], candidates[j]))) {
        out = true;
        break;
      }
    }
    if (!out) pool.push_back(i);
  }
  if (pool.empty()) pool.push_back(best);
  std::size_t chosen = pool.front();
  for (std::size_t i : pool) {
    if (candidates[i].area > candidates[chosen].area) chosen = i;
  }
  // The outline found may follow a wall's foot on some sides; the rim is the answer.
  Candidate answer = candidates[chosen];
  if (view) {
    const double across_02 = answer.x_pair_is_02 ? sy : sx;
    search.onto_rim(answer, *view, blurred_, valid_, across_02, answer.x_pair_is_02 ? sx : sy);
  }
  return report(answer, square, px_per_m);
}

DropBoxParams load_drop_box_params(const firmware_bridge::params::ParameterNode& root) {
  // The root may hold more (the caller's own groups); each group is checked for typos.
  DropBoxParams p;
  const auto box = root.child("box");
  box.expect_keys({"size_x_m", "size_y_m", "target_box_px", "size_tolerance", "aspect_tolerance",
                   "perpendicular_tolerance_deg", "corner_angle_tolerance_deg", "min_box_px"});
  p.size_x_m = box.number("size_x_m", 0.05, 20.0);
  p.size_y_m = box.number("size_y_m", 0.05, 20.0);
  p.target_box_px = box.number("target_box_px", 8.0, 1000.0);
  p.size_tolerance = box.number("size_tolerance", 0.01, 0.9);
  p.aspect_tolerance = box.number("aspect_tolerance", 0.01, 0.9);
  p.perpendicular_tolerance_deg = box.number("perpendicular_tolerance_deg", 0.5, 45.0);
  p.corner_angle_tolerance_deg = box.number("corner_angle_tolerance_deg", 0.1, 45.0);
  p.min_box_px = box.number("min_box_px", 4.0, 1000.0);

  const auto edges = root.child("edges");
  edges.expect_keys(
      {"blur_sigma_px", "canny_low", "canny_high", "mask_border_px", "orientation_tolerance_deg"});
  p.blur_sigma_px = edges.number("blur_sigma_px", 0.0, 10.0);
  p.canny_low = edges.number("canny_low", 1.0, 5000.0);
  p.canny_high = edges.number("canny_high", 1.0, 5000.0);
  if (p.canny_low > p.canny_high) edges.fail("canny_low", "at most canny_high");
  p.mask_border_px = edges.number("mask_border_px", 0.0, 50.0);
  p.orientation_tolerance_deg = edges.number("orientation_tolerance_deg", 1.0, 89.0);

  const auto seg = root.child("segments");
  seg.expect_keys({"hough_threshold_share", "min_segment_share", "max_line_gap_px", "max_segments",
                   "orientation_bin_deg", "max_corner_gap_share", "max_corner_overshoot_share"});
  p.hough_threshold_share = seg.number("hough_threshold_share", 0.01, 1.0);
  p.min_segment_share = seg.number("min_segment_share", 0.01, 1.0);
  p.max_line_gap_px = seg.number("max_line_gap_px", 0.0, 100.0);
  p.max_segments = static_cast<int>(seg.integer("max_segments", 2, 100000));
  p.orientation_bin_deg = seg.number("orientation_bin_deg", 0.5, 45.0);
  p.max_corner_gap_share = seg.number("max_corner_gap_share", 0.0, 2.0);
  p.max_corner_overshoot_share = seg.number("max_corner_overshoot_share", 0.0, 1.0);

  const auto ransac = root.child("ransac");
  ransac.expect_keys({"max_pairs", "seed"});
  p.max_pairs = static_cast<int>(ransac.integer("max_pairs", 1, 10000000));
  p.seed = static_cast<std::uint64_t>(ransac.integer("seed", 0, INT64_MAX));

  const auto v = root.child("verification");
  v.expect_keys({"corner_margin_px", "near_side_band_px", "far_side_extra_band_px",
                 "verify_band_px", "max_refit_shift_px", "min_side_support", "min_score",
                 "min_visible_share", "extension_start_share", "extension_end_share",
                 "max_extension_support", "max_extended_ends"});
  p.corner_margin_px = v.number("corner_margin_px", 0.0, 50.0);
  p.near_side_band_px = v.number("near_side_band_px", 1.0, 20.0);
  p.far_side_extra_band_px = v.number("far_side_extra_band_px", 0.0, 20.0);
  p.verify_band_px = v.number("verify_band_px", 0.0, 10.0);
  p.max_refit_shift_px = v.number("max_refit_shift_px", 0.1, 20.0);
  p.min_side_support = v.number("min_side_support", 0.01, 1.0);
  p.min_score = v.number("min_score", 0.01, 1.0);
  p.min_visible_share = v.number("min_visible_share", 0.01, 1.0);
  p.extension_start_share = v.number("extension_start_share", 0.0, 2.0);
  p.extension_end_share = v.number("extension_end_share", 0.0, 2.0);
  if (p.extension_end_share <= p.extension_start_share)
    v.fail("extension_end_share", "more than extension_start_share");
  p.max_extension_support = v.number("max_extension_support", 0.0, 1.0);
  p.max_extended_ends = static_cast<int>(v.integer("max_extended_ends", 0, 8));

  const auto sel = root.child("selection");
  sel.expect_keys({"nested_score_margin", "shadow_probe_px", "shadow_min_ratio", "shadow_max_ratio",
                   "shadow_max_spread", "strip_max_difference", "wall_face_tolerance_px",
                   "face_edge_margin_px", "face_probe_px", "face_min_contrast",
                   "face_contrast_ratio", "face_evidence_share"});
  p.nested_score_margin = sel.number("nested_score_margin", 0.0, 1.0);
  p.shadow_probe_px = sel.number("shadow_probe_px", 0.5, 20.0);
  p.shadow_min_ratio = sel.number("shadow_min_ratio", 0.0, 1.0);
  p.shadow_max_ratio = sel.number("shadow_max_ratio", 0.0, 1.0);
  if (p.shadow_max_ratio < p.shadow_min_ratio)
    sel.fail("shadow_max_ratio", "at least shadow_min_ratio");
  p.shadow_max_spread = sel.number("shadow_max_spread", 0.0, 1.0);
  p.strip_max_difference = sel.number("strip_max_difference", 0.0, 255.0);
  p.wall_face_tolerance_px = sel.number("wall_face_tolerance_px", 0.1, 20.0);
  p.face_edge_margin_px = sel.number("face_edge_margin_px", 0.0, 10.0);
  p.face_probe_px = sel.number("face_probe_px", 1.0, 20.0);
  p.face_min_contrast = sel.number("face_min_contrast", 0.0, 255.0);
  p.face_contrast_ratio = sel.number("face_contrast_ratio", 1.0, 100.0);
  p.face_evidence_share = sel.number("face_evidence_share", 0.0, 1.0);
  validate(p);
  return p;
}

}  // namespace autonomy::perception
