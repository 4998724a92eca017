# rig_campaign: fault-injection campaigns (docs/campaigns.md): the campaign file
# and its validation, the expansion into runs named by the hash of their
# specification, the run folders' bookkeeping (resume, retry), the local,
# GNU parallel and Slurm backends, the verdicts and the report.
hilrig_module(NAME rig_campaign
  SOURCES src/campaign_file.cpp src/sampling.cpp src/spec_hash.cpp src/run_spec.cpp
          src/run_folder.cpp src/verdict.cpp src/campaign_dir.cpp src/report.cpp
          src/progress.cpp src/backends.cpp src/campaign_command.cpp
  DEPENDS rig_faults rig_scenario rig_clock rig_supervisor firmware_bridge_params yaml-cpp
          nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE_DEPENDS OpenSSL::Crypto)
