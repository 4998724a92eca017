#pragma once
// Detection of the Challenge 3 objects (paper Sec. 4.2): coloured disks and
// orange objects in the picking MAV's down-facing colour camera.
//
// Per frame: the height-scaled bird's-eye image (scaled_birds_eye.hpp), HSV,
// one likelihood image per colour (colour_model.hpp), MSER blobs (OpenCV,
// Nister and Stewenius' linear-time algorithm) on each likelihood image where
// that colour occurs, and the blobs filtered by size, aspect ratio of the
// oriented bounding box, convexity, mean likelihood and contrast to the
// likelihood on a surrounding circle. Close to the ground, where an object is
// only partly in view, the shape criteria are dropped. In tracking mode only a
// window around the last position is transformed and only one colour searched.
// When the paper's scale makes a large bird's-eye image (up high, s near 1), the
// colours are first looked for in a coarser one and only windows around them are
// transformed at s: the paper's image where an object may be, not everywhere.
// The attached-object check looks for a very large blob of one colour in a
// reduced source image: the disk hanging from the gripper.
//
// Frames: body FRD, ground NED; `p_rel_ground_m` = object centre - body origin.
#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/perception/camera_model.hpp"
#include "autonomy/perception/colour_model.hpp"
#include "autonomy/perception/scaled_birds_eye.hpp"

namespace firmware_bridge::params {
class ParameterNode;
}

namespace autonomy::perception {

//! Shape and colour gates for one kind of object (see models/autonomy/object_perception.yaml).
struct ObjectShape {
  ObjectKind kind = ObjectKind::disk;
  double length_m = 0.2, width_m = 0.2;               //!< nominal size (disk: diameter twice) [m]
  double top_height_m = 0.02;                         //!< object top above the ground [m]
  double min_area_ratio = 0.5, max_area_ratio = 1.6;  //!< blob area over nominal area [1]
  double min_aspect = 1.0, max_aspect = 1.5;          //!< oriented box long over short side [1]
  double min_convexity = 0.85;                        //!< pixels over their convex hull's area [1]
};

struct ObjectDetectorParams {
  double target_object_px = 30;        //!< paper: the object's shorter side spans about 30 px
  double max_tilt_rad = 0.6;           //!< frames more tilted than this are not searched [rad]
  double min_height_m = 0.25;          //!< below this camera height nothing is searched [m]
  std::uint8_t seed_likelihood = 100;  //!< likelihood byte where a colour is said to occur
  int roi_margin_px = 8;               //!< margin around a colour's pixels for MSER [px]
  //! Above this many bird's-eye pixels the colours are found on a coarser image first [px].
  double coarse_search_above_px = 1.2e6;
  double coarse_scale_ratio = 0.5;  //!< the coarser image's scale over s [1]
  // MSER (cv::MSER::create)
  int mser_delta = 8;
  double mser_max_variation = 0.5;
  double min_mean_likelihood = 0.55;   //!< mean likelihood inside a blob [1]
  double min_contrast = 0.45;          //!< mean inside minus mean on the surrounding circle [1]
  double contrast_circle_scale = 1.6;  //!< circle radius over the blob's equivalent radius [1]
  int contrast_circle_samples = 32;
  double duplicate_distance_ratio = 0.5;  //!< blobs closer than this times the width merge [1]
  double shape_free_height_m = 1.0;       //!< below this camera height shapes are not tested [m]
  // Tracking
  double track_window_m = 1.5;  //!< half side of the tracking window on the plane [m]
  int track_max_misses = 5;     //!< misses before searching the whole frame again [frames]
  // Attached object
  double attached_scale = 0.125;             //!< the source image is reduced by this [1]
  double attached_min_area_fraction = 0.06;  //!< that blob over the reduced image's area [1]
  //! Where a held disk's top centre hangs, body FRD [m], and how far its blob's centroid may
  //! lie from there (the magnet's swing, the image's edge cutting the disk) [m]: a blob of
  //! the colour elsewhere (paint on the sand below) is not a held disk.
  Eigen::Vector3d attached_disk_body_m{0.0, 0.0, 0.39};
  double attached_max_offset_m = 0.12;
  std::uint8_t attached_likelihood = 26;  //!< likelihood byte of an attached-colour pixel
};

struct ObjectPerceptionConfig {
  ObjectDetectorParams detector;
  ObjectShape disk, orange_object;
  ColourModel colours;
};

//! One detected object.
struct ObjectDetection {
  ObjectKind kind = ObjectKind::disk;
  std::string colour;
  int colour_index = 0;
  cv::Point2d center_px;             //!< centre in the source image [px]
  Eigen::Vector3d p_rel_ground_m;    //!< centre - body origin, NED [m]
  Eigen::Vector2d p_plane_m;         //!< centre in the camera's aligned plane frame [m]
  double length_m = 0, width_m = 0;  //!< oriented bounding box [m]
  double area_m2 = 0;
  double mean_likelihood = 0, contrast = 0, convexity = 0;
  double score = 0;  //!< in [0, 1]: mean likelihood times contrast
  bool shape_tested = true;
};

//! What one frame gave, with the counters a log or a benchmark wants.
struct ObjectFrameResult {
  std::vector<ObjectDetection> detections;
  bool searched = false;  //!< false: height or attitude out of range
  bool tracking = false;
  double scale = 0;
  double coarse_scale = 0;  //!< scale of the coarse search image; 0: none, searched at `scale`
  int mser_regions = 0;
  int rejected = 0;
  cv::Size view_size;   //!< the bird's-eye image searched (the coarse one if any) [px]
  long roi_pixels = 0;  //!< pixels given to MSER, all colours
  //! Thread CPU time of the stages: bird's-eye, HSV and likelihood, blobs [ms].
  double transform_ms = 0, likelihood_ms = 0, blobs_ms = 0;
  //! With ObjectDetector::set_explain(true): why each MSER region was refused.
  std::vector<std::string> explanations;
};

//! The attached-object check's answer.
struct AttachedCheck {
  bool attached = false;
  double area_fraction = 0;  //!< largest blob of the colour where a held disk hangs [1]
};

class ObjectDetector {
 public:
  ObjectDetector(const CameraModel& camera, ObjectPerceptionConfig config);

  //! Searches an RGB image (CV_8UC3, the camera's size) taken at attitude
  //! `q_ground_body` (v_ground = q v_body) and body height `height_m` above the ground.
  ObjectFrameResult detect(const cv::Mat& rgb, const Eigen::Quaterniond& q_ground_body,
                           double height_m);
  //! Tracking mode: from the next frame search only around `p_rel_ground_m` for `colour`.
  void track(int colour_index, const Eigen::Vector3d& p_rel_ground_m);
  void stop_tracking();
  //! Records in each result why every refused blob was refused (for evaluations).
  void set_explain(bool on) { explain_ = on; }
  bool tracking() const { return track_.has_value(); }
  //! Whether a disk of colour `colour_index` hangs in view (a very large blob).
  AttachedCheck attached(const cv::Mat& rgb, int colour_index);

  const ObjectPerceptionConfig& config() const { return config_; }
  const CameraModel& camera() const { return camera_; }

 private:
  struct Track {
    int colour_index;
    Eigen::Vector3d p_rel_ground_m;
    int misses = 0;
  };
  //! Where a blob's contrast circle is read: its own likelihood image, or the coarse one
  //! around a window (the circle may reach beyond the window).
  struct Surroundings {
    const ScaledBirdsEye* view;
    const cv::Mat* likelihood;
  };
  const ObjectShape& shape_of(int colour_index) const;
  void search_coarse_to_fine(const cv::Mat& rgb, const GroundAlignedFrame& frame, double s,
                             const std::vector<int>& colours, bool test_shape,
                             ObjectFrameResult& result);
  void search_view(const cv::Mat& rgb, const GroundAlignedFrame& frame, double s,
                   const cv::Rect2d* window, const std::vector<int>& colours,
                   const Surroundings* surroundings, bool test_shape, ObjectFrameResult& result);
  void search_colour(int colour_index, const cv::Mat& likelihood, const Surroundings& around,
                     bool test_shape, ObjectFrameResult& result);
  std::optional<ObjectDetection> evaluate_blob(int colour_index, const std::vector<cv::Point>& blob,
                                               const cv::Mat& likelihood,
                                               const Surroundings& around, bool test_shape,
                                               std::string* why) const;
  //! The object's area in the current bird's-eye image [px].
  double nominal_area_px(int colour_index) const;
  //! Mean likelihood (0..1) on a circle of `radius_m` around a plane point; -1: no sample.
  double circle_likelihood(const Surroundings& around, const Eigen::Vector2d& centre_plane_m,
                           double radius_m, double plane_height_m) const;
  void locate(ObjectDetection& d, const cv::Point2d& centre_birds_eye_px) const;
  void merge_duplicates(ObjectFrameResult& result) const;

  CameraModel camera_;
  ObjectPerceptionConfig config_;
  ScaledBirdsEyeTransform transform_;
  ColourLikelihoodTable table_;
  cv::Ptr<cv::MSER> mser_;
  std::optional<Track> track_;
  bool explain_ = false;
  // Per-frame scratch.
  ScaledBirdsEye view_, coarse_view_;
  std::vector<cv::Mat> coarse_likelihood_;
  cv::Mat hsv_, small_, small_hsv_, inner_, smoothed_;
  std::vector<cv::Mat> likelihood_;
};

//! Reads models/autonomy/object_perception.yaml; the prototypes come from the file it
//! names (`colour_prototypes`, relative to its folder). Throws ParameterError.
ObjectPerceptionConfig load_object_perception_config(const std::filesystem::path& path);

}  // namespace autonomy::perception
