#pragma once
// The run in Foxglove's well-known schemas, beside the rig's own channels in
// the same run.mcap, so Foxglove's 3D, Image and Log panels show it without a
// converter (schema names and fields from Foxglove's schema documentation;
// tests/rig_record checks every message against the schemas Foxglove
// publishes in @foxglove/schemas):
//
// | topic                     | schema                    | rate                          |
// |---------------------------|---------------------------|-------------------------------|
// | /tf                       | foxglove.FrameTransforms  | with the truth (50 Hz)        |
// | /scene                    | foxglove.SceneUpdate      | once at the start             |
// | /paths/<mav>              | foxglove.PosesInFrame     | path_publish_period_s         |
// | /log                      | foxglove.Log              | state changes, events, faults |
// | /cameras/<mav>/<camera>   | foxglove.CompressedImage  | --record-cameras RATE (off)   |
//
// Frames: "field" is the arena frame (x, y on the ground, z up, as p_world);
// "<mav>" its body (x forward, y left, z up); "<mav>/<camera>" a camera's
// optical frame (OpenCV: x right, y down, z along the view);
// "landing_platform" the platform top's centre, x along the vehicle's heading.
// The scene's static shapes are in "field"; the MAVs' and the vehicle's boxes
// are frame-locked to their own frames, so the transforms move them.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rig/record/json_text.hpp"
#include "rig/record/recorder.hpp"

namespace rig::record {

//! Schema names Foxglove recognises (the names are the contract).
inline constexpr std::string_view kFrameTransformsSchemaName = "foxglove.FrameTransforms";
inline constexpr std::string_view kSceneUpdateSchemaName = "foxglove.SceneUpdate";
inline constexpr std::string_view kPosesInFrameSchemaName = "foxglove.PosesInFrame";
inline constexpr std::string_view kLogSchemaName = "foxglove.Log";

//! JSON schemas (jsonschema encoding) of what this file writes.
std::string frame_transforms_json_schema();
std::string scene_update_json_schema();
std::string poses_in_frame_json_schema();
std::string log_json_schema();

//! foxglove.LogLevel.
enum class LogLevel { debug = 1, info = 2, warning = 3, error = 4 };

//! One camera of a MAV as the recording shows it.
struct CameraView {
  std::string name{};                                         //!< e.g. "bottom"
  Eigen::Vector3d p_body_camera_m = Eigen::Vector3d::Zero();  //!< optical centre in body [m]
  Eigen::Quaterniond q_body_camera = Eigen::Quaterniond::Identity();  //!< optical to body
  bool record_images = false;  //!< its frames go to /cameras/<mav>/<name>
};

//! One MAV as the recording shows it.
struct MavView {
  std::string id{};
  std::vector<CameraView> cameras{};
  Eigen::Vector3d box_size_m{0.9, 0.9, 0.35};  //!< the box drawn for it [m]
  bool payload = false;  //!< a picking MAV: run.mcap gets its /payload/<mav> channel
};

//! Tunables (models/record/recorder.yaml: `foxglove`).
struct FoxgloveViewOptions {
  std::uint64_t path_sample_period_ns = 500'000'000;     //!< one path pose per this [ns]
  std::uint64_t path_publish_period_ns = 2'000'000'000;  //!< a path message per this [ns]
  std::size_t path_max_poses = 240;    //!< beyond: every second pose is dropped (whole run kept)
  std::uint64_t camera_period_ns = 0;  //!< a camera image per this [ns]; 0: no images
  double camera_scale = 0.25;          //!< image size relative to the camera's
  int jpeg_quality = 80;               //!< OpenCV's IMWRITE_JPEG_QUALITY
};

//! The static shapes of the scene, in the field frame.
struct SceneGeometry {
  double arena_half_x_m = 0, arena_half_y_m = 0;    //!< the arena's outline
  std::vector<Eigen::Vector2d> track_world_m;       //!< the vehicle's track (closed), if any
  Eigen::Vector3d platform_size_m{1.5, 1.5, 0.05};  //!< the platform's box [m]
};

//! An image as the camera publishes it (rows of `channels` bytes per pixel).
struct ImageView {
  int width = 0, height = 0, channels = 1, stride = 0;
  std::span<const std::uint8_t> data{};
};

//! Writes the Foxglove channels of one recording through its Recorder.
class FoxgloveView {
 public:
  //! Declares every channel (appending their topics to `topics`, indexed by channel id).
  FoxgloveView(Recorder& recorder, std::vector<std::string>& topics, std::vector<MavView> mavs,
               bool landing_platform, FoxgloveViewOptions options);

  //! The scene's shapes, written once (at the start of the run).
  void scene(std::uint64_t t_ns, const SceneGeometry& geometry);
  //! MAV `mav` (index) is at this pose: its transforms and, when due, its path.
  void mav_pose(std::uint64_t t_ns, std::size_t mav, const Eigen::Vector3d& p_world_m,
                const Eigen::Quaterniond& q_world_body);
  //! The platform top's centre and the vehicle's heading.
  void platform_pose(std::uint64_t t_ns, const Eigen::Vector3d& p_world_m, double heading_rad);
  //! A line in the Log panel from `name` (e.g. "mav1/mission", "faults").
  void log(std::uint64_t t_ns, LogLevel level, std::string_view name, std::string_view message);
  //! A frame of camera `camera` (index) of MAV `mav`: encoded and written when due.
  void camera_frame(std::uint64_t t_ns, std::size_t mav, std::size_t camera,
                    const ImageView& image);

  //! Camera images written and those that could not be encoded.
  std::uint64_t images_written() const { return images_written_; }
  std::uint64_t images_failed() const { return images_failed_; }

 private:
  struct Path {
    std::vector<std::pair<Eigen::Vector3d, Eigen::Quaterniond>> poses{};
    std::uint64_t stride_ns = 0, sample_due_ns = 0, publish_due_ns = 0;
  };
  struct Camera {
    ChannelId channel = 0;
    std::uint64_t due_ns = 0;
  };

  void write(ChannelId channel, std::uint64_t t_ns);
  void transform(std::string_view parent, std::string_view child, const Eigen::Vector3d& p,
                 const Eigen::Quaterniond& q, std::uint64_t t_ns);
  void publish_path(std::uint64_t t_ns, std::size_t mav);

  Recorder& recorder_;
  std::vector<MavView> mavs_;
  FoxgloveViewOptions options_;
  ChannelId tf_ = 0, scene_ = 0, log_ = 0;
  std::vector<ChannelId> paths_;
  std::vector<std::vector<Camera>> cameras_;
  std::vector<Path> path_state_;
  bool landing_platform_ = false;
  std::uint64_t images_written_ = 0, images_failed_ = 0;
  JsonText json_;
};

}  // namespace rig::record
