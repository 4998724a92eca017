#pragma once
// The key series of a run as CSV files in the run folder's series/ subfolder,
// in the layout of docs/run-folder.md that scripts/plot_run.py draws:
//
// | file                 | columns                                                              |
// |----------------------|----------------------------------------------------------------------|
// | arena.csv            | shape, x_m, y_m  (one point per row, polylines in row order)         |
// | trajectories.csv     | t_s, body, kind, p_x_m, p_y_m, p_z_m, yaw_rad                        |
// | heights.csv          | t_s, body, true_height_m, baro_height_m, corrected_height_m,         |
// |                      | lidar_height_m  (empty field = no value)                             |
// | mission_events.csv   | t_s, body, state  (the state entered at t_s)                         |
//
// Positions in the field frame (origin at the arena centre, x y on the
// ground, z up) [m]; times simulated [s].

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rig/record/csv_series_writer.hpp"

namespace rig::record {

//! What a trajectory row belongs to (drawn differently in the top view).
enum class BodyKind { mav, target, object };

//! Writes the four series files of one run. Not thread-safe.
class RunSeriesWriter {
 public:
  //! Creates `run_folder`/series/ and the four files with their headers; throws std::system_error.
  explicit RunSeriesWriter(const std::filesystem::path& run_folder);

  //! A polyline of the arena drawing (e.g. "arena", "track", "drop_zone"); closed if `closed`.
  void shape(std::string_view name, const std::vector<std::pair<double, double>>& xy_m,
             bool closed);
  //! One pose sample of `body` at `t_s` [s], position [m], yaw [rad].
  void pose(double t_s, std::string_view body, BodyKind kind, double x_m, double y_m, double z_m,
            double yaw_rad);
  //! Height estimates of `body` above ground [m]; NaN where a source has no value.
  void heights(double t_s, std::string_view body, double true_m, double baro_m, double corrected_m,
               double lidar_m);
  //! `body` entered mission state `state` at `t_s`.
  void mission_event(double t_s, std::string_view body, std::string_view state);
  //! Pushes buffered rows to the files (call about once per simulated second).
  void flush();

  //! The series/ folder.
  const std::filesystem::path& folder() const { return folder_; }

 private:
  std::filesystem::path folder_;
  CsvSeriesWriter arena_, trajectories_, heights_, events_;
};

//! The text of a BodyKind in trajectories.csv ("mav", "target", "object").
std::string_view to_string(BodyKind kind);

}  // namespace rig::record
