#pragma once
// The contract every emulated device of a run keeps, and the order the run
// calls them in. The order is what keeps lockstep deterministic: what a
// device puts on its wire at a period boundary never depends on thread timing.
//
// Each physics step (after the world stepped and the faults applied), in step
// order: the flight controllers first (the N1's estimate reads the shared GNSS
// atmosphere before the base station's receiver advances it at an epoch), then
// the foot switches, the payloads, the radio and the cameras:
//   step(t)           sample the world, queue the device's outputs stamped t
// At the period boundary t, in stage order (the FC broadcast last: it closes
// the period, so everything stamped up to t is at the autonomy before it):
//   write_outputs(t)  put what is due by t on the wire
// After the period's replies (the period pump takes the FC's input itself:
// in lockstep up to the movement frame that ends the autonomy's step):
//   receive(t)        take what the host sent, stamped t
//
//   stage:  foot switches, payload, cameras, radio, flight controller

#include <cstdint>

namespace rig::app {

//! The end of a physics step on both clocks the devices read: the world's own
//! (steps × step, what the physics and sensor models see) and the wire's stamp.
struct StepTime {
  std::int64_t t_ns = 0;  //!< stamp of the step's end [ns]
  double t_s = 0.0;       //!< the world's time at the step's end [s]
};

//! Where a device sits in the period's order; lower stages write first
//! (step_rank() gives the order of the physics steps).
enum class DeviceStage : std::uint8_t {
  foot_switches = 0,
  payload = 1,
  cameras = 2,
  radio = 3,
  flight_controller = 4,
};

//! The position of `stage` in the order of the physics steps (lower first).
constexpr int step_rank(DeviceStage stage) {
  switch (stage) {
    case DeviceStage::flight_controller:
      return 0;
    case DeviceStage::foot_switches:
      return 1;
    case DeviceStage::payload:
      return 2;
    case DeviceStage::radio:
      return 3;
    case DeviceStage::cameras:
      return 4;
  }
  return 5;
}

class Device {
 public:
  virtual ~Device() = default;
  virtual DeviceStage stage() const = 0;
  //! Every physics step, at its end.
  virtual void step(const StepTime& t) = 0;
  //! At the period boundary `t_ns`: outputs due by then onto the wire.
  virtual void write_outputs(std::int64_t t_ns) = 0;
  //! After the period's replies: the host's input, stamped `t_ns`.
  virtual void receive(std::int64_t t_ns) = 0;
};

}  // namespace rig::app
