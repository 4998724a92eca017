#pragma once
// What a run records as it goes: RUN/run.mcap (rig/record/run_recording.hpp:
// truth, the N1's traffic, counters, downlink, fault events) and RUN/series/*.csv
// (poses and heights at 25 Hz, mission events, the arena's shapes for the
// pictures). The session calls it once per period after the period's inputs.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rig/app/ground_station.hpp"
#include "rig/app/scenario_builder.hpp"
#include "rig/record/run_recording.hpp"
#include "rig/record/run_series.hpp"

namespace rig::app {

class RunRecords {
 public:
  //! Opens both in `out_dir` and hooks the recording to each MAV's N1 and, with
  //! `record_cameras_hz` > 0, to its cameras (images at that rate, 0: none).
  //! `tap` (the live view; may be null) sees every channel and message from the first.
  RunRecords(const std::filesystem::path& models_dir, const std::filesystem::path& out_dir,
             const RunWorld& world, const std::vector<std::unique_ptr<Mav>>& mavs,
             double record_cameras_hz = 0, record::RecorderTap* tap = nullptr);

  //! After period `period` ended at `t_ns`.
  void period(std::int64_t t_ns, std::int64_t period, const GroundStation& ground);
  void downlink(const DownlinkReceipt& receipt);
  void fault_event(double t_s, const std::string& device, std::string_view kind,
                   std::string_view phase);
  //! The run ends at `t_ns`: what follows (shutdown) is not recorded.
  void finish(std::int64_t t_ns);
  void flush() { series_->flush(); }
  //! result.json's "recording" object.
  std::string summary_json() const { return recording_->summary_json(); }

 private:
  void series(double t_s, const GroundStation& ground);
  void treasure_hunt_shapes();
  record::PayloadSample payload_sample(const Mav& m) const;
  void disk_positions(const char* shape);
  std::vector<record::MavView> views(bool record_images) const;
  void draw_scene();

  const RunWorld& world_;
  const std::vector<std::unique_ptr<Mav>>& mavs_;
  std::unique_ptr<record::RunRecording> recording_;
  std::unique_ptr<record::RunSeriesWriter> series_;
};

}  // namespace rig::app
