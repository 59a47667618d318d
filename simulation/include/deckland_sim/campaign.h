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
  Keep keep = Keep::all;  ///< what each run keeps besides its outcome.json
  /// On SIGTERM or SIGINT: no run is started any more, the signal is forwarded to the runs (each
  /// in its own process group), and a run has this long to finish before it is stopped and
  /// discarded (its folder removed); a second signal stops them at once.
  int grace_s = 10;
  /// A claim (claim.h) not refreshed for this long is stale and taken over.
  double claim_timeout_s = 600;
  SafetyLimits limits;
};

struct CampaignResult {
  int ran = 0;          ///< runs completed by this campaign (outcome.json written)
  int skipped = 0;      ///< kept from before (--resume)
  int failed = 0;       ///< runs whose process failed (error.txt)
  int taken = 0;        ///< seeds claimed or completed by another campaign meanwhile
  int discarded = 0;    ///< runs stopped by a signal, their folders removed
  int not_started = 0;  ///< seeds not started because of a signal
  int stop_signal = 0;  ///< the signal that stopped the campaign (0: none)
};

/// The folder of one seed's run inside a campaign folder.
std::string seedDir(const std::string& out_dir, std::uint64_t seed);

/// Run the campaign's seeds of this shard, each claimed first (claim.h): a seed that another
/// campaign holds, or completed since this one started, is counted as taken, not run. Throws
/// std::runtime_error when a process cannot start.
CampaignResult runCampaign(const Scenario& scenario, const PilotFactory& make_pilot,
                           const CampaignOptions& options);

/// Write out_dir/summary.json over the outcome.json files of seeds first..last found in out_dir
/// (a seed without one is running while a live claim holds it, failed with error.txt, else
/// missing); returns the JSON text.
std::string writeSummary(const std::string& out_dir, std::uint64_t first_seed,
                         std::uint64_t last_seed, const std::string& scenario_path,
                         double claim_timeout_s = 600);

}  // namespace deckland::sim
