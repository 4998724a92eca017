#pragma once
// The cameras a user may name in a request: every models/cameras/<name>.yaml,
// as the autonomy's perception sees it. Where models/autonomy/perception.yaml
// configures the camera (the landing cameras), its id and usable field are
// taken from there; otherwise the lens's whole field is used.
#include <filesystem>
#include <map>
#include <string>

#include "autonomy/perception/camera_model.hpp"
#include "firmware_bridge/camera_model/camera_description.hpp"

namespace autonomy::perception_tool {

struct CatalogueCamera {
  perception::CameraModel model;
  firmware_bridge::camera_model::PixelFormat format;
};

class CameraCatalogue {
 public:
  explicit CameraCatalogue(std::filesystem::path models_dir);
  //! The camera `name` (file stem in models/cameras); throws std::invalid_argument if none.
  const CatalogueCamera& get(const std::string& name);

 private:
  std::filesystem::path models_dir_;
  std::map<std::string, CatalogueCamera> cameras_;
};

}  // namespace autonomy::perception_tool
