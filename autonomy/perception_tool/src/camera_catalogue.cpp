#include "autonomy/perception_tool/camera_catalogue.hpp"

#include <stdexcept>

#include "autonomy/perception/config.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::perception_tool {

namespace cm = firmware_bridge::camera_model;
using firmware_bridge::params::ParameterNode;

CameraCatalogue::CameraCatalogue(std::filesystem::path models_dir)
    : models_dir_(std::move(models_dir)) {}

const CatalogueCamera& CameraCatalogue::get(const std::string& name) {
  if (auto it = cameras_.find(name); it != cameras_.end()) return it->second;
  const std::filesystem::path dir = models_dir_ / "cameras";
  // A name is a file stem: no path separators, no way out of models/cameras.
  if (name.empty() || name.find_first_of("/\\.") != std::string::npos ||
      !std::filesystem::exists(dir / (name + ".yaml")) || name == "roles")
    throw std::invalid_argument("camera: no camera '" + name + "' in " + dir.string());
  const cm::CameraDescription description = cm::load_camera_description(dir / (name + ".yaml"));
  CatalogueCamera camera;
  camera.format = description.format;
  bool configured = false;
  const std::filesystem::path perception = models_dir_ / "autonomy" / "perception.yaml";
  if (std::filesystem::exists(perception)) {
    const ParameterNode cams = ParameterNode::load_file(perception).child("cameras");
    for (std::size_t i = 0; i < cams.size() && !configured; ++i) {
      if (cams.element(i).text("camera_file") != name) continue;
      camera.model = perception::load_camera(cams.element(i), dir);
      configured = true;
    }
  }
  if (!configured) {
    camera.model.name = name;
    camera.model.id = description.camera_id;
    camera.model.lens = description.lens;
    const cm::BodyFrdMount mount = cm::to_body_frd(description.mount);
    camera.model.R_body_camera = mount.R_body_camera;
    camera.model.p_body_camera_m = mount.p_body_camera_m;
    camera.model.max_incidence_rad = description.lens.max_half_angle_rad;
  }
  return cameras_.emplace(name, std::move(camera)).first->second;
}

}  // namespace autonomy::perception_tool
