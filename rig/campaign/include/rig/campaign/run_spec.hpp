#pragma once
// The runs of a campaign: the matrix of an entry expanded into concrete runs,
// each with its own scenario (the base scenario with the seed, clock, time
// limit, overrides and the drawn fault set written in), and the hash of its
// full specification that names its folder. Two runs with the same
// specification are one run; changing anything that changes a run (a fault
// parameter, the seed, the camera scale...) gives a new folder, while labels
// and expectations do not: they are judged again at report time.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rig/campaign/campaign_file.hpp"

namespace rig::campaign {

struct RunSpec {
  // What determines the run (hashed).
  std::string scenario_yaml{};  //!< the complete scenario file of this run
  std::uint64_t seed = 0;
  std::string clock{};  //!< as the scenario says it (written into scenario_yaml)
  double camera_scale = 1.0;

  // Labels and expectations (not hashed).
  std::string entry{};
  std::string scenario{};                  //!< the base scenario's name
  std::string fault_set{};                 //!< "" without one
  int sample = 0;                          //!< index of the parameter draw
  std::vector<std::string> fault_kinds{};  //!< every kind in the run's schedule
  Expectation expect = Expectation::survived;
  std::vector<Limit> limits{};
  double ceiling_m = 20.0;

  //! The hashed part, canonical (sorted keys).
  nlohmann::json spec_json() const;
  //! spec.json's text: spec_json() indented by 2, with a final newline.
  std::string spec_text() const;
  //! The run's folder name: the first 16 hex digits of SHA-256(spec_text()), so
  //! `sha256sum runs/<id>/spec.json` begins with the folder's name.
  std::string id() const;
  //! The labels and expectations as campaign.json lists them (with "id").
  nlohmann::json index_json() const;
  //! A run's labels back from campaign.json.
  static RunSpec from_index_json(const nlohmann::json& j);
};

//! Every run of the campaign, entries in file order, then scenario, fault set, sample,
//! seed, clock, camera scale. Validates each distinct scenario the campaign makes
//! (Scenario::load and FaultSchedule::load, the extremes of every sampling range too);
//! throws ParameterError naming the campaign file, line and key. Runs with the same id
//! (the same specification written twice) are kept once.
std::vector<RunSpec> expand(const CampaignFile& campaign);

}  // namespace rig::campaign
