#include "autonomy/perception/birds_eye.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace autonomy::perception {

void render_birds_eye(const cv::Mat& source, const CameraModel& camera,
                      const GroundAlignedFrame& frame, const PlaneRect& rect, double scale_px_per_m,
                      int node_stride_px, BirdsEyeView& out, unsigned char fill) {
  out.scale_px_per_m = scale_px_per_m;
  out.x0_m = rect.x0_m;
  out.y0_m = rect.y0_m;
  const int width = std::max(1, static_cast<int>(std::lround(rect.width_m() * scale_px_per_m)));
  const int height = std::max(1, static_cast<int>(std::lround(rect.height_m() * scale_px_per_m)));
  const int s = std::max(1, node_stride_px);
  const int nu = (width - 1) / s + 2;  // nodes at u = 0, s, ..., >= width - 1
  const int nv = (height - 1) / s + 2;

  std::vector<cv::Point3d> rays(static_cast<std::size_t>(nu) * nv);
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const Eigen::Vector2d p = out.to_plane(i * s, j * s);
      const Eigen::Vector3d c = frame.to_camera(p.x(), p.y());
      rays[j * nu + i] = cv::Point3d(c.x(), c.y(), c.z());
    }
  }
  std::vector<cv::Point2d> nodes;
  project_points(camera, rays, nodes);

  out.map.create(height, width, CV_32FC2);
  const float inv_s = 1.0f / static_cast<float>(s);
  for (int v = 0; v < height; ++v) {
    const int j = v / s;
    const float fy = static_cast<float>(v - j * s) * inv_s;
    cv::Vec2f* row = out.map.ptr<cv::Vec2f>(v);
    for (int u = 0; u < width; ++u) {
      const int i = u / s;
      const float fx = static_cast<float>(u - i * s) * inv_s;
      const cv::Point2d& a = nodes[j * nu + i];
      const cv::Point2d& b = nodes[j * nu + i + 1];
      const cv::Point2d& c = nodes[(j + 1) * nu + i];
      const cv::Point2d& d = nodes[(j + 1) * nu + i + 1];
      // A cell with any corner off the lens has no reliable interpolation.
      if (a.x < -1e5 || b.x < -1e5 || c.x < -1e5 || d.x < -1e5) {
        row[u] = cv::Vec2f(-1.0f, -1.0f);
        continue;
      }
      const float top_x = static_cast<float>(a.x + (b.x - a.x) * fx);
      const float top_y = static_cast<float>(a.y + (b.y - a.y) * fx);
      const float bot_x = static_cast<float>(c.x + (d.x - c.x) * fx);
      const float bot_y = static_cast<float>(c.y + (d.y - c.y) * fx);
      const float x = top_x + (bot_x - top_x) * fy;
      const float y = top_y + (bot_y - top_y) * fy;
      const bool in = x >= 0.0f && y >= 0.0f && x <= static_cast<float>(camera.width_px - 1) &&
                      y <= static_cast<float>(camera.height_px - 1);
      row[u] = in ? cv::Vec2f(x, y) : cv::Vec2f(-1.0f, -1.0f);
    }
  }
  cv::remap(source, out.image, out.map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar(fill));
}

}  // namespace autonomy::perception
