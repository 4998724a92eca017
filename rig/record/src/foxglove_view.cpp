#include "rig/record/foxglove_view.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rig/record/foxglove_image.hpp"

namespace rig::record {

namespace {

using J = nlohmann::ordered_json;

// ---- schemas: what this file writes, in JSON Schema ------------------------

J object(J properties) {
  J required = J::array();
  for (const auto& [name, _] : properties.items()) required.push_back(name);
  return {{"type", "object"}, {"properties", std::move(properties)}, {"required", required}};
}
J number() {
  return {{"type", "number"}};
}
J integer() {
  return {{"type", "integer"}};
}
J text() {
  return {{"type", "string"}};
}
J boolean() {
  return {{"type", "boolean"}};
}
J array_of(J items) {
  return {{"type", "array"}, {"items", std::move(items)}};
}
J time_schema() {
  return object({{"sec", {{"type", "integer"}, {"minimum", 0}}},
                 {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}});
}
J vec3_schema() {
  return object({{"x", number()}, {"y", number()}, {"z", number()}});
}
J quaternion_schema() {
  return object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}});
}
J pose_schema() {
  return object({{"position", vec3_schema()}, {"orientation", quaternion_schema()}});
}
J color_schema() {
  return object({{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}});
}

std::string top(std::string_view title, std::string_view description, J body) {
  body["title"] = title;
  body["description"] = description;
  return body.dump();
}

// ---- message pieces ---------------------------------------------------------

void stamp(JsonText& j, std::string_view key, std::uint64_t t_ns) {
  j.key(key)
      .begin_object()
      .field("sec", t_ns / 1'000'000'000)
      .field("nsec", t_ns % 1'000'000'000)
      .end_object();
}

void quaternion(JsonText& j, std::string_view key, const Eigen::Quaterniond& q) {
  j.key(key)
      .begin_object()
      .field("x", q.x())
      .field("y", q.y())
      .field("z", q.z())
      .field("w", q.w())
      .end_object();
}

void pose(JsonText& j, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  j.key("pose").begin_object().xyz("position", p.x(), p.y(), p.z());
  quaternion(j, "orientation", q);
  j.end_object();
}

struct Rgba {
  double r, g, b, a;
};

void color(JsonText& j, std::string_view key, Rgba c) {
  j.key(key).begin_object().field("r", c.r).field("g", c.g).field("b", c.b).field("a", c.a);
  j.end_object();
}

//! Opens a SceneEntity; the caller adds its primitives with the arrays below, then
//! close_entity() writes the arrays it did not use as empty ones.
void open_entity(JsonText& j, std::uint64_t t_ns, std::string_view frame, std::string_view id,
                 bool frame_locked) {
  j.begin_object();
  stamp(j, "timestamp", t_ns);
  j.field("frame_id", frame).field("id", id);
  j.key("lifetime").begin_object().field("sec", 0).field("nsec", 0).end_object();  // forever
  j.field("frame_locked", frame_locked);
  j.key("metadata").begin_array().end_array();
}

void empty_arrays(JsonText& j, std::initializer_list<std::string_view> keys) {
  for (const auto key : keys) j.key(key).begin_array().end_array();
}

void line_loop(JsonText& j, const std::vector<Eigen::Vector3d>& points, double thickness_m,
               Rgba c) {
  j.begin_object().field("type", 1);  // LINE_LOOP
  pose(j, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  j.field("thickness", thickness_m).field("scale_invariant", false);
  j.key("points").begin_array();
  for (const auto& p : points)
    j.begin_object().field("x", p.x()).field("y", p.y()).field("z", p.z()).end_object();
  j.end_array();
  color(j, "color", c);
  j.key("colors").begin_array().end_array();
  j.key("indices").begin_array().end_array();
  j.end_object();
}

void cube(JsonText& j, const Eigen::Vector3d& centre, const Eigen::Vector3d& size, Rgba c) {
  j.begin_object();
  pose(j, centre, Eigen::Quaterniond::Identity());
  j.xyz("size", size.x(), size.y(), size.z());
  color(j, "color", c);
  j.end_object();
}

void label(JsonText& j, const Eigen::Vector3d& at, std::string_view words, Rgba c) {
  j.begin_object();
  pose(j, at, Eigen::Quaterniond::Identity());
  j.field("billboard", true).field("font_size", 14.0).field("scale_invariant", true);
  color(j, "color", c);
  j.field("text", words).end_object();
}

constexpr Rgba kArenaColour{0.9, 0.9, 0.9, 1.0};
constexpr Rgba kTrackColour{0.55, 0.55, 0.55, 1.0};
constexpr Rgba kMavColour{0.15, 0.45, 0.95, 0.9};
constexpr Rgba kPlatformColour{0.75, 0.15, 0.15, 0.9};
constexpr Rgba kLabelColour{1.0, 1.0, 1.0, 1.0};

}  // namespace

std::string frame_transforms_json_schema() {
  const J transform = object({{"timestamp", time_schema()},
                              {"parent_frame_id", text()},
                              {"child_frame_id", text()},
                              {"translation", vec3_schema()},
                              {"rotation", quaternion_schema()}});
  return top(kFrameTransformsSchemaName,
             "Transforms between the rig's frames (field, bodies, cameras)",
             object({{"transforms", array_of(transform)}}));
}

std::string scene_update_json_schema() {
  const J line = object({{"type", {{"type", "integer"}, {"enum", {0, 1, 2}}}},
                         {"pose", pose_schema()},
                         {"thickness", number()},
                         {"scale_invariant", boolean()},
                         {"points", array_of(vec3_schema())},
                         {"color", color_schema()},
                         {"colors", array_of(color_schema())},
                         {"indices", array_of(integer())}});
  const J cube =
      object({{"pose", pose_schema()}, {"size", vec3_schema()}, {"color", color_schema()}});
  const J label = object({{"pose", pose_schema()},
                          {"billboard", boolean()},
                          {"font_size", number()},
                          {"scale_invariant", boolean()},
                          {"color", color_schema()},
                          {"text", text()}});
  // The primitives the rig does not draw are always empty arrays.
  const J unused = array_of({{"type", "object"}});
  const J entity = object({{"timestamp", time_schema()},
                           {"frame_id", text()},
                           {"id", text()},
                           {"lifetime", time_schema()},
                           {"frame_locked", boolean()},
                           {"metadata", array_of(object({{"key", text()}, {"value", text()}}))},
                           {"arrows", unused},
                           {"cubes", array_of(cube)},
                           {"spheres", unused},
                           {"cylinders", unused},
                           {"lines", array_of(line)},
                           {"triangles", unused},
                           {"texts", array_of(label)},
                           {"models", unused}});
  const J deletion = object({{"timestamp", time_schema()}, {"type", integer()}, {"id", text()}});
  return top(kSceneUpdateSchemaName, "The arena, the track, the MAVs and the vehicle as shapes",
             object({{"deletions", array_of(deletion)}, {"entities", array_of(entity)}}));
}

std::string poses_in_frame_json_schema() {
  return top(kPosesInFrameSchemaName, "A MAV's path so far (thinned to a bounded length)",
             object({{"timestamp", time_schema()},
                     {"frame_id", text()},
                     {"poses", array_of(pose_schema())}}));
}

std::string log_json_schema() {
  return top(kLogSchemaName, "Mission state changes, mission events and fault events",
             object({{"timestamp", time_schema()},
                     {"level", {{"type", "integer"}, {"enum", {0, 1, 2, 3, 4, 5}}}},
                     {"message", text()},
                     {"name", text()},
                     {"file", text()},
                     {"line", {{"type", "integer"}, {"minimum", 0}}}}));
}

FoxgloveView::FoxgloveView(Recorder& recorder, std::vector<std::string>& topics,
                           std::vector<MavView> mavs, bool landing_platform,
                           FoxgloveViewOptions options)
    : recorder_(recorder),
      mavs_(std::move(mavs)),
      options_(options),
      landing_platform_(landing_platform) {
  auto add = [&](const std::string& topic, std::string_view name, const std::string& schema) {
    topics.push_back(topic);
    return recorder_.add_channel(topic, name, schema);
  };
  tf_ = add("/tf", kFrameTransformsSchemaName, frame_transforms_json_schema());
  scene_ = add("/scene", kSceneUpdateSchemaName, scene_update_json_schema());
  log_ = add("/log", kLogSchemaName, log_json_schema());
  for (const auto& m : mavs_) {
    paths_.push_back(add("/paths/" + m.id, kPosesInFrameSchemaName, poses_in_frame_json_schema()));
    path_state_.push_back({.stride_ns = options_.path_sample_period_ns});
  }
  for (const auto& m : mavs_) {
    auto& cameras = cameras_.emplace_back();
    for (const auto& c : m.cameras) {
      Camera camera;
      if (c.record_images && options_.camera_period_ns > 0) {
        camera.channel = add("/cameras/" + m.id + "/" + c.name, kCompressedImageSchemaName,
                             compressed_image_json_schema());
      }
      cameras.push_back(camera);
    }
  }
}

void FoxgloveView::write(ChannelId channel, std::uint64_t t_ns) {
  recorder_.write(channel, t_ns, t_ns, json_.str());
}

void FoxgloveView::transform(std::string_view parent, std::string_view child,
                             const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                             std::uint64_t t_ns) {
  json_.begin_object();
  stamp(json_, "timestamp", t_ns);
  json_.field("parent_frame_id", parent).field("child_frame_id", child);
  json_.xyz("translation", p.x(), p.y(), p.z());
  quaternion(json_, "rotation", q);
  json_.end_object();
}

void FoxgloveView::scene(std::uint64_t t_ns, const SceneGeometry& g) {
  json_.clear();
  json_.begin_object().key("deletions").begin_array().end_array().key("entities").begin_array();

  open_entity(json_, t_ns, "field", "arena", false);
  empty_arrays(json_, {"arrows", "cubes", "spheres", "cylinders"});
  json_.key("lines").begin_array();
  const double hx = g.arena_half_x_m, hy = g.arena_half_y_m;
  line_loop(json_, {{-hx, -hy, 0.02}, {hx, -hy, 0.02}, {hx, hy, 0.02}, {-hx, hy, 0.02}}, 0.15,
            kArenaColour);
  if (!g.track_world_m.empty()) {
    std::vector<Eigen::Vector3d> track;
    for (const auto& p : g.track_world_m) track.emplace_back(p.x(), p.y(), 0.02);
    line_loop(json_, track, 0.3, kTrackColour);
  }
  json_.end_array();
  empty_arrays(json_, {"triangles", "texts", "models"});
  json_.end_object();

  for (const auto& m : mavs_) {
    open_entity(json_, t_ns, m.id, m.id, true);
    empty_arrays(json_, {"arrows"});
    json_.key("cubes").begin_array();
    cube(json_, Eigen::Vector3d::Zero(), m.box_size_m, kMavColour);
    json_.end_array();
    empty_arrays(json_, {"spheres", "cylinders", "lines", "triangles"});
    json_.key("texts").begin_array();
    label(json_, {0, 0, m.box_size_m.z() + 0.4}, m.id, kLabelColour);
    json_.end_array();
    empty_arrays(json_, {"models"});
    json_.end_object();
  }
  if (landing_platform_) {
    open_entity(json_, t_ns, "landing_platform", "landing_platform", true);
    empty_arrays(json_, {"arrows"});
    json_.key("cubes").begin_array();
    cube(json_, {0, 0, -g.platform_size_m.z() / 2}, g.platform_size_m, kPlatformColour);
    json_.end_array();
    empty_arrays(json_, {"spheres", "cylinders", "lines", "triangles", "texts", "models"});
    json_.end_object();
  }
  json_.end_array().end_object();
  write(scene_, t_ns);
}

void FoxgloveView::mav_pose(std::uint64_t t_ns, std::size_t mav, const Eigen::Vector3d& p_world_m,
                            const Eigen::Quaterniond& q_world_body) {
  if (mav >= mavs_.size()) return;
  const auto& m = mavs_[mav];
  json_.clear();
  json_.begin_object().key("transforms").begin_array();
  transform("field", m.id, p_world_m, q_world_body, t_ns);
  for (const auto& c : m.cameras) {
    transform(m.id, m.id + "/" + c.name, c.p_body_camera_m, c.q_body_camera, t_ns);
  }
  json_.end_array().end_object();
  write(tf_, t_ns);

  // The path keeps one pose per stride; when it is full every second pose goes
  // and the stride doubles, so the whole run stays in a bounded message.
  auto& path = path_state_[mav];
  if (t_ns >= path.sample_due_ns) {
    path.poses.emplace_back(p_world_m, q_world_body);
    path.sample_due_ns = t_ns + path.stride_ns;
    if (path.poses.size() > options_.path_max_poses) {
      std::size_t kept = 0;
      for (std::size_t i = 0; i < path.poses.size(); i += 2) path.poses[kept++] = path.poses[i];
      path.poses.resize(kept);
      path.stride_ns *= 2;
    }
  }
  if (t_ns >= path.publish_due_ns) {
    publish_path(t_ns, mav);
    path.publish_due_ns = t_ns + options_.path_publish_period_ns;
  }
}

void FoxgloveView::publish_path(std::uint64_t t_ns, std::size_t mav) {
  json_.clear();
  json_.begin_object();
  stamp(json_, "timestamp", t_ns);
  json_.field("frame_id", "field").key("poses").begin_array();
  for (const auto& [p, q] : path_state_[mav].poses) {
    json_.begin_object().xyz("position", p.x(), p.y(), p.z());
    quaternion(json_, "orientation", q);
    json_.end_object();
  }
  json_.end_array().end_object();
  write(paths_[mav], t_ns);
}

void FoxgloveView::platform_pose(std::uint64_t t_ns, const Eigen::Vector3d& p_world_m,
                                 double heading_rad) {
  if (!landing_platform_) return;
  json_.clear();
  json_.begin_object().key("transforms").begin_array();
  transform("field", "landing_platform", p_world_m,
            Eigen::Quaterniond(Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ())), t_ns);
  json_.end_array().end_object();
  write(tf_, t_ns);
}

void FoxgloveView::log(std::uint64_t t_ns, LogLevel level, std::string_view name,
                       std::string_view message) {
  json_.clear();
  json_.begin_object();
  stamp(json_, "timestamp", t_ns);
  json_.field("level", static_cast<int>(level))
      .field("message", message)
      .field("name", name)
      .field("file", "")
      .field("line", 0)
      .end_object();
  write(log_, t_ns);
}

void FoxgloveView::camera_frame(std::uint64_t t_ns, std::size_t mav, std::size_t camera,
                                const ImageView& image) {
  if (mav >= cameras_.size() || camera >= cameras_[mav].size()) return;
  auto& c = cameras_[mav][camera];
  if (c.channel == 0 || t_ns < c.due_ns) return;
  c.due_ns = (t_ns / options_.camera_period_ns + 1) * options_.camera_period_ns;
  const int type = image.channels == 3 ? CV_8UC3 : CV_8UC1;
  const bool fits = image.width > 0 && image.height > 0 &&
                    (image.channels == 1 || image.channels == 3) &&
                    image.stride >= image.width * image.channels &&
                    image.data.size() >= static_cast<std::size_t>(image.stride) * image.height;
  if (!fits) {
    ++images_failed_;
    return;
  }
  // OpenCV only reads the bytes here (the Mat does not own or change them).
  const cv::Mat frame(image.height, image.width, type, const_cast<std::uint8_t*>(image.data.data()),
                      static_cast<std::size_t>(image.stride));
  cv::Mat small;
  const cv::Size size(
      std::max(1, static_cast<int>(std::lround(image.width * options_.camera_scale))),
      std::max(1, static_cast<int>(std::lround(image.height * options_.camera_scale))));
  cv::resize(frame, small, size, 0, 0, cv::INTER_AREA);
  if (image.channels == 3) cv::cvtColor(small, small, cv::COLOR_RGB2BGR);  // imencode wants BGR
  std::vector<std::uint8_t> jpeg;
  if (!cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality})) {
    ++images_failed_;
    return;
  }
  const auto& m = mavs_[mav];
  const std::string message =
      compressed_image_json(t_ns, m.id + "/" + m.cameras[camera].name, jpeg, "jpeg");
  recorder_.write(c.channel, t_ns, t_ns, message);
  ++images_written_;
}

}  // namespace rig::record
