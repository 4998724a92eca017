#include "rig/campaign/campaign_dir.hpp"

#include <fstream>
#include <stdexcept>

namespace rig::campaign {

namespace fs = std::filesystem;

CampaignDir::CampaignDir(fs::path dir) : dir_(fs::absolute(std::move(dir)).lexically_normal()) {}

void CampaignDir::write(const CampaignFile& campaign, const std::vector<RunSpec>& runs) const {
  fs::create_directories(dir_ / "runs");
  nlohmann::json index = {{"name", campaign.name},
                          {"description", campaign.description},
                          {"file", fs::absolute(campaign.file).string()},
                          {"runs", nlohmann::json::array()}};
  for (const auto& r : runs) {
    RunFolder(run_dir(r.id())).prepare(r);
    index["runs"].push_back(r.index_json());
  }
  write_file_atomically(dir_ / "campaign.yaml", read_file(campaign.file));
  write_file_atomically(dir_ / "campaign.json", index.dump(1) + "\n");
}

nlohmann::json CampaignDir::header() const {
  std::ifstream in(dir_ / "campaign.json");
  if (!in)
    throw std::runtime_error((dir_ / "campaign.json").string() +
                             ": no campaign here (rig campaign run FILE --out DIR makes one)");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error((dir_ / "campaign.json").string() + ": unreadable: " + e.what());
  }
}

std::vector<IndexedRun> CampaignDir::runs() const {
  const auto index = header();
  std::vector<IndexedRun> out;
  for (const auto& j : index.value("runs", nlohmann::json::array())) {
    const std::string id = j.value("id", "");
    out.push_back({id, RunSpec::from_index_json(j), RunFolder(run_dir(id))});
  }
  return out;
}

RunStatus status_of(const IndexedRun& run) {
  RunStatus s;
  s.run = &run;
  s.state = run.folder.state();
  if (s.state == RunState::done) {
    s.result = run.folder.result();
    s.record = run.folder.record();
    s.verdict = judge_run(run.spec, s.result, s.record.value_or(nlohmann::json::object()));
  }
  return s;
}

StatusCounts count(const std::vector<RunStatus>& statuses) {
  StatusCounts c;
  for (const auto& s : statuses) {
    ++c.runs;
    switch (s.state) {
      case RunState::done:
        ++c.done;
        if (s.failed())
          ++c.failed;
        else
          ++c.passed;
        break;
      case RunState::interrupted:
        ++c.interrupted;
        break;
      case RunState::pending:
        ++c.pending;
        break;
    }
  }
  return c;
}

}  // namespace rig::campaign
