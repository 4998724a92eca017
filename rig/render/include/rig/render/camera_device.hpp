#pragma once
// The rig's emulated camera: renders the scene for its vehicle pose, applies
// the sensor and the scheduled faults, and publishes the frame on its stream
// (firmware_bridge/camera). One object per camera, stepped at the camera's rate
// by the rig's clock; the world adapter supplies Scene and Pose.
//
// Faults: drop (sequence advances, nothing sent), freeze (last image again, new
// header), occlusions (drawn on the image), disconnected (the stream's listener
// and readers close; when the fault ends the camera comes back with its
// sequence restarting at 0, as a USB camera re-enumerating).

#include <cstdint>

#include "firmware_bridge/camera/frame_server.hpp"
#include "rig/render/camera_faults.hpp"
#include "rig/render/renderer.hpp"
#include "rig/render/sensor_effects.hpp"

namespace rig::render {

struct CameraDeviceFaults : CameraFaults {
  bool disconnected = false;  //!< the camera is off the bus
};

//! What one capture did, for the recorder.
struct CaptureResult {
  bool published = false;      //!< a frame went to the stream
  std::uint32_t sequence = 0;  //!< this exposure's sequence number
  FrameTruth truth;            //!< the true imperfections of this frame
  RenderStats render;
  const Image* image = nullptr;  //!< the published image, valid until the next capture
};

class CameraDevice {
 public:
  //! `seed` drives the sensor's noise and drifts; throws std::system_error if the address is taken.
  CameraDevice(const CameraConfig& camera, const GroundAppearance& ground,
               const firmware_bridge::transport::DeviceUri& address,
               firmware_bridge::camera::FrameServerOptions options, std::uint64_t seed);

  //! Exposes one frame at `timestamp_us` (flight controller clock) and publishes it.
  CaptureResult capture(const Scene& scene, const Pose& vehicle_pose, std::uint64_t timestamp_us,
                        const CameraDeviceFaults& faults = {});

  //! Off the USB bus until plug_in(): its reader's connection closes and no reader is
  //! accepted (FrameServer::unplug); the caller exposes no frames meanwhile.
  void unplug() { server_.unplug(); }
  //! Back on the bus: accepts readers again and, re-enumerated, counts from sequence 0.
  void plug_in();

  firmware_bridge::camera::FrameServer& server() { return server_; }
  const Renderer& renderer() const { return renderer_; }

 private:
  CameraConfig camera_;
  Renderer renderer_;
  SensorSimulator sensor_;
  CameraFaultFilter faults_;
  firmware_bridge::camera::FrameServer server_;
  Image image_;
  std::uint32_t sequence_ = 0;
  bool have_captured_ = false;
};

}  // namespace rig::render
