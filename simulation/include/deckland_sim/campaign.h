#pragma once
/// \file
/// \brief Monte-Carlo campaigns: one landing per seed, in forked worker processes, each result
/// written as soon as its run ends (DIR/seed_NNNNNN/outcome.json), so that an interrupted campaign
/// keeps them and `resume` finishes it; DIR/summary.json over every seed of the range present.
///
/// Runs are independent processes (fork): no state is shared between seeds, so a seed's outcome
/// is the same whatever the number of jobs, the shard or the order.

#include <cstdint>
#include <string>

#include "deckland_sim/pilot.h"
#include "deckland_sim/run.h"
#include "deckland_sim/scenario.h"

namespace deckland::sim {

struct CampaignOptions {
  std::string out_dir;
  std::uint64_t first_seed = 1, last_seed = 1;  ///< inclusive
  int jobs = 1;                                 ///< worker processes at a time, >= 1
  int shard_index = 1,
      shard_count = 1;    ///< this process runs seeds with (k % n) == i - 1, k the seed's rank
  bool resume = false;    ///< skip seeds whose outcome.json exists
  bool progress = false;  ///< draw a progress bar on stderr
  bool plots = false;     ///< per-run plots (slow: one Python process a run)
  int save_frames = 0;    ///< camera frames saved per run
  SafetyLimits limits;
};

struct CampaignResult {
  int ran = 0, skipped = 0, failed = 0;
};

/// The folder of one seed's run inside a campaign folder.
std::string seedDir(const std::string& out_dir, std::uint64_t seed);

/// Run the campaign's seeds of this shard. Throws std::runtime_error when a process cannot start.
CampaignResult runCampaign(const Scenario& scenario, const PilotFactory& make_pilot,
                           const CampaignOptions& options);

/// Write out_dir/summary.json over the outcome.json files of seeds first..last found in out_dir;
/// returns the JSON text.
std::string writeSummary(const std::string& out_dir, std::uint64_t first_seed,
                         std::uint64_t last_seed, const std::string& scenario_path);

}  // namespace deckland::sim
