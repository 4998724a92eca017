// The orders of the device contract (device.hpp): whatever order the devices
// are added in, the flight controller steps first and writes last.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "rig/app/mav_devices.hpp"

namespace {

using rig::app::DeviceStage;

struct Recorder final : rig::app::Device {
  Recorder(std::string n, DeviceStage s, std::vector<std::string>& log)
      : name(std::move(n)), stage_(s), log_(log) {}
  DeviceStage stage() const override { return stage_; }
  void step(const rig::app::StepTime&) override { log_.push_back("step " + name); }
  void write_outputs(std::int64_t) override { log_.push_back("write " + name); }
  void receive(std::int64_t) override { log_.push_back("receive " + name); }
  std::string name;
  DeviceStage stage_;
  std::vector<std::string>& log_;
};

TEST(DeviceSchedule, CallsEveryDeviceInStageOrderAndScenarioOrderWithinAStage) {
  std::vector<std::string> log;
  Recorder fc1("mav1/fc", DeviceStage::flight_controller, log);
  Recorder feet1("mav1/feet", DeviceStage::foot_switches, log);
  Recorder cams1("mav1/cameras", DeviceStage::cameras, log);
  Recorder fc2("mav2/fc", DeviceStage::flight_controller, log);
  Recorder feet2("mav2/feet", DeviceStage::foot_switches, log);
  Recorder radio("radio", DeviceStage::radio, log);
  Recorder payload2("mav2/payload", DeviceStage::payload, log);
  rig::app::DeviceSchedule schedule;
  for (auto* d : {&fc1, &feet1, &cams1, &fc2, &feet2, &payload2, &radio}) schedule.add(*d);
  schedule.write_outputs(20'000'000);
  EXPECT_EQ(log, (std::vector<std::string>{"write mav1/feet", "write mav2/feet",
                                           "write mav2/payload", "write mav1/cameras",
                                           "write radio", "write mav1/fc", "write mav2/fc"}));
  log.clear();
  schedule.step({.t_ns = 1'000'000, .t_s = 0.001});
  EXPECT_EQ(log, (std::vector<std::string>{"step mav1/fc", "step mav2/fc", "step mav1/feet",
                                           "step mav2/feet", "step mav2/payload", "step radio",
                                           "step mav1/cameras"}));
}

}  // namespace
