#pragma once
// The `detect` program's work, one JSON line at a time (docs/perception-tools.md):
//
//   request  {"id": any, "image": path, "camera": name in models/cameras,
//             "detector": "landing_pattern" | "objects" | "drop_box",
//             "quaternion_wxyz": [w, x, y, z] (body FRD -> NED), "height_m": h,
//             "pattern_height_m": h_p (landing_pattern only; default from the models)}
//   answer   {"id": ..., "status": "ok" | "error", "message": ..., "detections": [...]}
//
// An image smaller than the camera's resolution by a common factor is taken with
// the intrinsics scaled. Nothing a line holds can stop the next line.
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "autonomy/perception_tool/camera_catalogue.hpp"

namespace autonomy::perception_tool {

class DetectService {
 public:
  explicit DetectService(std::filesystem::path models_dir);
  ~DetectService();
  //! The answer to one request line (never throws for anything the line holds).
  std::string answer_line(const std::string& line);
  //! The same on a parsed request (throws std::invalid_argument naming the field).
  nlohmann::json answer(const nlohmann::json& request);

 private:
  struct Detectors;
  std::filesystem::path models_dir_;
  CameraCatalogue cameras_;
  std::unique_ptr<Detectors> detectors_;
};

}  // namespace autonomy::perception_tool
