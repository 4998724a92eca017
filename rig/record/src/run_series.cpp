#include "rig/record/run_series.hpp"

namespace rig::record {

namespace fs = std::filesystem;

namespace {
fs::path make_folder(const fs::path& run_folder) {
  fs::create_directories(run_folder / "series");
  return run_folder / "series";
}
}  // namespace

std::string_view to_string(BodyKind kind) {
  switch (kind) {
    case BodyKind::mav:
      return "mav";
    case BodyKind::target:
      return "target";
    case BodyKind::object:
      return "object";
  }
  return "object";
}

RunSeriesWriter::RunSeriesWriter(const fs::path& run_folder)
    : folder_(make_folder(run_folder)),
      arena_(folder_ / "arena.csv", {"shape", "x_m", "y_m"}),
      trajectories_(folder_ / "trajectories.csv",
                    {"t_s", "body", "kind", "p_x_m", "p_y_m", "p_z_m", "yaw_rad"}),
      heights_(folder_ / "heights.csv", {"t_s", "body", "true_height_m", "baro_height_m",
                                         "corrected_height_m", "lidar_height_m"}),
      events_(folder_ / "mission_events.csv", {"t_s", "body", "state"}) {}

void RunSeriesWriter::shape(std::string_view name,
                            const std::vector<std::pair<double, double>>& xy_m, bool closed) {
  for (const auto& [x, y] : xy_m) arena_.write_row({std::string(name), x, y});
  if (closed && !xy_m.empty()) {
    arena_.write_row({std::string(name), xy_m.front().first, xy_m.front().second});
  }
}

void RunSeriesWriter::pose(double t_s, std::string_view body, BodyKind kind, double x_m, double y_m,
                           double z_m, double yaw_rad) {
  trajectories_.write_row(
      {t_s, std::string(body), std::string(to_string(kind)), x_m, y_m, z_m, yaw_rad});
}

void RunSeriesWriter::heights(double t_s, std::string_view body, double true_m, double baro_m,
                              double corrected_m, double lidar_m) {
  heights_.write_row({t_s, std::string(body), true_m, baro_m, corrected_m, lidar_m});
}

void RunSeriesWriter::mission_event(double t_s, std::string_view body, std::string_view state) {
  events_.write_row({t_s, std::string(body), std::string(state)});
}

void RunSeriesWriter::flush() {
  arena_.flush();
  trajectories_.flush();
  heights_.flush();
  events_.flush();
}

}  // namespace rig::record
