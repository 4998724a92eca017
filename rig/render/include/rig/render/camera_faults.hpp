#pragma once
// Camera faults that change the image (the device layer handles dropped frames
// and disconnects on the stream): partial occlusion by a cable hanging over the
// lens or by an object dangling under the gripper, and a frozen image.
// Occluders sit millimetres to centimetres from the lens, far out of focus, so
// they are drawn in image space as soft-edged dark shapes.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "rig/render/sensor_effects.hpp"

namespace rig::render {

struct Occlusion {
  enum class Kind { cable, dangling_object };
  Kind kind = Kind::cable;
  //! cable: a quadratic Bezier p0 -> p2 with control p1; dangling object: centre p0.
  //! In normalised image coordinates (0..1 across width and height).
  Eigen::Vector2d p0{0, 0}, p1{0.5, 0.5}, p2{1, 1};
  double size = 0.03;  //!< cable width, or the object's radius, as a fraction of the image height
  double softness = 0.01;  //!< width of the blurred edge, as a fraction of the image height
  double value_dn = 20;    //!< brightness of the occluder [DN]
};

//! Draws the occluders over `image`; returns the share of pixels at least half covered.
double apply_occlusions(Image& image, const std::vector<Occlusion>& occlusions);

//! The faults active for one frame.
struct CameraFaults {
  bool drop = false;    //!< the frame is lost (the sequence number still advances)
  bool freeze = false;  //!< the camera repeats its last image
  std::vector<Occlusion> occlusions;
};

//! Applies CameraFaults to a stream of fresh images.
class CameraFaultFilter {
 public:
  //! Returns the image to deliver (nullptr when dropped); `fresh` may be modified.
  const Image* process(Image& fresh, const CameraFaults& faults, FrameTruth& truth);

 private:
  Image last_;
  bool have_last_ = false;
};

}  // namespace rig::render
