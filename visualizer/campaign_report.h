// A finished campaign's outputs: the table (table.md, table.csv,
// table.json), every run (runs.csv), the pictures (plots/: Fig. 4;
// reports/: FBR beside FBE on each cell's first seed) and index.md linking
// them, in the campaign's directory.
#pragma once

#include <string>
#include <vector>

#include "simulator/experiment/campaign.h"
#include "simulator/experiment/campaign_runner.h"
#include "visualizer/gl_context.h"

namespace rendezvous {

// `records`: every run of `plan`, as RunCampaign returns them.
void WriteCampaignReport(const CampaignPlan& plan, const std::vector<RunRecord>& records, const std::string& directory,
                         MapCache& maps, RenderBackend backend);

}  // namespace rendezvous
