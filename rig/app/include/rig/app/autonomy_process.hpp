#pragma once
// One MAV's autonomy as the run sees it: the process the rig starts with a
// generated configuration naming the MAV's devices (RUN/<id>-autonomy.yaml,
// log in RUN/logs/autonomy-<id>.log), and the MAV's FC line, where its replies
// come in (the period pump's ReplySource). A MAV whose autonomy the rig does
// not start (start_autonomy: false, rig serve) keeps its line for an external
// onboard PC.

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "rig/app/period_pump.hpp"
#include "rig/app/radio_network.hpp"
#include "rig/app/scenario_builder.hpp"
#include "rig/supervisor/child_process.hpp"

namespace rig::app {

struct AutonomyLaunch {
  std::filesystem::path binary{};      //!< the autonomy program
  std::filesystem::path models_dir{};  //!< models/, as the autonomy reads it
  std::filesystem::path out_dir{};     //!< the run folder
  bool lockstep = true;                //!< synchronous perception (frames before the broadcast)
  double control_period_s = 0.02;      //!< the scenario's, written into the configuration
  std::uint64_t mission_seed = 1;      //!< the mission's random choices (from the scenario's seed)
  double max_flight_time_s = 600;      //!< the autonomy lands after this long in the air
};

class AutonomyLine final : public ReplySource {
 public:
  explicit AutonomyLine(Mav& mav) : mav_(mav) {}

  //! Writes the configuration and starts the process; throws std::system_error.
  void start(const AutonomyLaunch& launch, RadioNetwork& radio, const FieldOrigin& origin);
  //! SIGTERM-like request to release control and exit.
  void request_stop();
  //! Ends it (SIGTERM, SIGKILL after `grace`) if it still runs.
  void terminate(std::chrono::milliseconds grace);
  //! How it ended; none while it runs or if it never started.
  const std::optional<supervisor::ExitStatus>& exit() const { return exit_; }

  std::string name() const override { return mav_.setup.id; }
  bool has_process() const override { return process_ != nullptr; }
  bool take_reply(std::int64_t t_ns) override;
  void take_all(std::int64_t t_ns) override;
  bool alive() override;

 private:
  Mav& mav_;
  std::unique_ptr<supervisor::ChildProcess> process_;
  std::optional<supervisor::ExitStatus> exit_;
};

}  // namespace rig::app
