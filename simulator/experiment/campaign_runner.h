// Runs a campaign's batch runs (simulator/experiment/campaign.h) on worker threads, one
// result file per run in <directory>/runs/, written atomically, so an
// interrupted campaign resumes where it stopped; shards run apart and merge.
// Progress goes to stderr (a bar on a terminal, one line per run otherwise).
#pragma once

#include <memory>
#include <mutex>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "simulator/experiment/campaign.h"
#include "simulator/world/ground_truth_map.h"

namespace rendezvous {

// Maps loaded once per campaign, shared by its workers.
class MapCache {
 public:
  std::shared_ptr<const GroundTruthMap> Get(const std::string& path);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const GroundTruthMap>> maps_;
};

// <directory>/runs/<run id>.json
std::string RunPath(const std::string& directory, const CampaignRun& run);
// The record of `run` in `directory`, or nullopt when absent or stale (a
// file of another config, or not JSON: writes are atomic, so not ours).
std::optional<RunRecord> ReadRecord(const std::string& directory, const CampaignRun& run,
                                    nlohmann::json* result = nullptr);

struct CampaignRunOptions {
  std::string directory;  // Holds runs/.
  int jobs = 1;
  std::string shard;  // "i/n", empty: all runs.
  // Copy the finished runs of these shard outputs in and run nothing.
  std::vector<std::string> merge_directories;
  bool quiet = false;
};

struct CampaignProgress {
  int finished = 0;                   // Runs this call ran.
  std::vector<std::string> failures;  // One line per failed run.
  bool interrupted = false;           // Ctrl-C or SIGTERM: what finished is kept.
  std::vector<RunRecord> records;     // Every run of the plan in the directory now.
};

// Runs what of the plan (or its shard) is not in the directory yet.
CampaignProgress RunCampaign(const CampaignPlan& plan, const CampaignRunOptions& options, MapCache& maps);

}  // namespace rendezvous
