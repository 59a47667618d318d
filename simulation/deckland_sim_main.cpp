// deckland_sim: one closed-loop landing, or a campaign over seeds (docs/architecture.md's
// contract).
//
//   deckland_sim --scenario S.yaml [--seed N] [--out DIR]
//   deckland_sim --scenario S.yaml --seeds A-B [--jobs J] [--shard i/n] [--resume] --out DIR
//   deckland_sim --status --out DIR [--seeds A-B]
//
// The pilot is the simulation layer's ScriptedPilot placeholder until the library's landing
// system is plugged in (see simulation/include/deckland_sim/pilot.h).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <regex>

#include "deckland/input_error.h"
#include "deckland_sim/campaign.h"
#include "deckland_sim/campaign_files.h"
#include "deckland_sim/library_pilot.h"
#include "deckland_sim/renderer.h"
#include "deckland_sim/run.h"
#include "deckland_sim/scenario.h"

using namespace deckland::sim;

int main(int argc, char** argv) {
  setLlvmpipeThreads();  // one rendering thread a process, unless LP_NUM_THREADS says otherwise
  CLI::App app{"deckland_sim: closed-loop landings on a simulated moving deck"};
  std::string scenario_path, out_dir, seeds, shard = "1/1";
  long long seed = -1;
  int jobs = 1, frames = -1;
  bool resume = false, no_plots = false, plots = false, no_render = false;
  app.add_option("--scenario", scenario_path, "scenario YAML (required but with --status)")
      ->check(CLI::ExistingFile);
  app.add_option("--seed", seed, "seed of a single run (default: the scenario's)")
      ->check(CLI::Range(0LL, std::numeric_limits<long long>::max()));
  app.add_option("--out", out_dir, "output folder (default: current folder for one run)");
  app.add_option("--seeds", seeds, "campaign over seeds A-B (inclusive)");
  app.add_option("--jobs", jobs, "campaign: worker processes")->check(CLI::Range(1, 1024));
  app.add_option("--shard", shard, "campaign: run shard i of n (1 <= i <= n), e.g. 2/4");
  app.add_flag("--resume", resume, "campaign: keep the runs already done in --out");
  app.add_flag("--no-plots", no_plots, "single run: no matplotlib plots");
  app.add_flag("--plots", plots, "campaign: plots for every run (slow)");
  app.add_option("--frames", frames,
                 "camera frames saved as PNG per run (default: 4 single, 0 campaign)");
  app.add_flag("--no-render", no_render, "no camera images at all (faster; the pilot gets none)");
  std::string keep = "all";
  int grace_s = 10;
  double claim_timeout_s = 600;
  bool status = false, collect = false;
  app.add_option("--keep", keep,
                 "what each run keeps besides outcome.json: all (trajectory, frames, plots), "
                 "outcome (nothing else), failed (everything, for runs that did not land or were "
                 "unsafe)")
      ->check(CLI::IsMember({"all", "outcome", "failed"}));
  app.add_option("--grace", grace_s,
                 "campaign: seconds a run in flight has to finish after SIGTERM or SIGINT before "
                 "it is stopped and discarded")
      ->check(CLI::Range(0, 3600));
  app.add_option("--claim-timeout", claim_timeout_s,
                 "campaign: seconds after which a claim on a seed not refreshed is stale (taken "
                 "over)")
      ->check(CLI::Range(1.0, 1e7));
  app.add_flag("--collect", collect,
               "campaign: also write DIR/outcomes.jsonl, every outcome of the range in one file");
  app.add_flag("--status", status,
               "print the seeds of DIR done, running, missing and failed (all shards), run "
               "nothing");
  std::string pilot_name = "deckland";
  std::string landing_config = deckland::sim::defaultConfigDir() + "/landing.yaml";
  std::string perception_config = deckland::sim::defaultConfigDir() + "/perception.yaml";
  app.add_option("--pilot", pilot_name,
                 "deckland (the library's landing system, default) or scripted (the simulation's "
                 "placeholder that flies on GPS and range only)")
      ->check(CLI::IsMember({"deckland", "scripted"}));
  app.add_option("--landing-config", landing_config, "guidance parameters (config/landing.yaml)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--perception-config", perception_config,
                 "perception parameters (config/perception.yaml)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::smatch m;
  const std::regex range_re(R"(^(\d{1,18})-(\d{1,18})$)"), shard_re(R"(^(\d{1,9})/(\d{1,9})$)");
  if (!seeds.empty() &&
      (!std::regex_match(seeds, m, range_re) || std::stoull(m[1]) > std::stoull(m[2]))) {
    std::cerr << "deckland_sim: --seeds expects A-B with A <= B, got '" << seeds << "'\n";
    return 2;
  }
  if (status) {
    if (out_dir.empty()) {
      std::cerr << "deckland_sim: --status needs --out DIR\n";
      return 2;
    }
    std::uint64_t first = 0, last = 0;
    if (!seeds.empty()) {
      first = std::stoull(m[1]);
      last = std::stoull(m[2]);
    } else if (!campaignRange(out_dir, first, last)) {
      std::cerr << "deckland_sim: --status: no campaign in " << out_dir
                << " (no summary.json, no seed folder); give --seeds A-B\n";
      return 2;
    }
    const SeedStates st = seedStates(out_dir, first, last, claim_timeout_s);
    std::printf(
        "%s: seeds %llu-%llu: %d done (%d landed, %d unsafe), %d running, %d missing, "
        "%d failed\n",
        out_dir.c_str(), static_cast<unsigned long long>(first),
        static_cast<unsigned long long>(last), st.done, st.landed, st.unsafe, st.running,
        st.missing, st.failed);
    return 0;
  }
  if (scenario_path.empty()) {
    std::cerr << "deckland_sim: --scenario is required\n";
    return 2;
  }
  const Keep keep_what = keep == "outcome"  ? Keep::outcome
                         : keep == "failed" ? Keep::failed
                                            : Keep::all;
  if (plots && keep_what == Keep::outcome) {
    std::cerr << "deckland_sim: --plots needs the trajectory, which --keep outcome does not keep\n";
    return 2;
  }
  try {
    Scenario sc = loadScenario(scenario_path);
    if (no_render) sc.render = false;
    const PilotFactory pilot = pilot_name == "scripted" ? scriptedPilotFactory()
                                                        : deckland::sim::libraryPilotFactory(
                                                              landing_config, perception_config);
    if (seeds.empty()) {
      if (seed >= 0) sc.seed = static_cast<std::uint64_t>(seed);
      RunOptions ro;
      ro.out_dir = out_dir.empty() ? "." : out_dir;
      ro.plots = !no_plots;
      ro.save_frames = frames;
      ro.keep = keep_what;
      prepareSharedTables(sc);
      const Outcome o = runLanding(sc, pilot, ro);
      std::printf(
          "seed %llu: %s  landed=%d unsafe=%d  sim %.1f s  wall %.2f s  (%.1fx real time)  -> "
          "%s/outcome.json\n",
          static_cast<unsigned long long>(o.seed), o.end_reason.c_str(), o.landed, o.unsafe,
          o.sim_time_s, o.wall_time_s, o.sim_time_s / std::max(o.wall_time_s, 1e-9),
          ro.out_dir.c_str());
      return 0;
    }
    CampaignOptions co;
    co.first_seed = std::stoull(m[1]);
    co.last_seed = std::stoull(m[2]);
    if (!std::regex_match(shard, m, shard_re) || std::stoi(m[1]) < 1 ||
        std::stoi(m[1]) > std::stoi(m[2])) {
      std::cerr << "deckland_sim: --shard expects i/n with 1 <= i <= n, got '" << shard << "'\n";
      return 2;
    }
    co.shard_index = std::stoi(m[1]);
    co.shard_count = std::stoi(m[2]);
    if (out_dir.empty()) {
      std::cerr << "deckland_sim: a campaign needs --out DIR\n";
      return 2;
    }
    co.out_dir = out_dir;
    co.jobs = jobs;
    co.resume = resume;
    co.plots = plots;
    co.save_frames = frames < 0 ? 0 : frames;
    co.keep = keep_what;
    co.grace_s = grace_s;
    co.claim_timeout_s = claim_timeout_s;
    co.progress = isatty(STDERR_FILENO);
    const CampaignResult r = runCampaign(sc, pilot, co);
    if (r.stop_signal != 0) {  // stopped: further signals do not cut the summary and last line
      std::signal(SIGTERM, SIG_IGN);
      std::signal(SIGINT, SIG_IGN);
    }
    const nlohmann::json s = nlohmann::json::parse(
        writeSummary(out_dir, co.first_seed, co.last_seed, sc.source, claim_timeout_s));
    if (collect && r.stop_signal == 0) collectOutcomes(out_dir, co.first_seed, co.last_seed);
    std::string line = "campaign: ";
    if (r.stop_signal != 0)
      line += std::string("stopped by ") + (r.stop_signal == SIGINT ? "SIGINT" : "SIGTERM") + ": ";
    line += std::to_string(r.ran) + " run, " + std::to_string(r.skipped) + " kept from before, " +
            std::to_string(r.failed) + " failed";
    if (r.taken > 0) line += ", " + std::to_string(r.taken) + " taken by another campaign";
    if (r.stop_signal != 0)
      line += ", " + std::to_string(r.discarded) + " discarded, " + std::to_string(r.not_started) +
              " not started; " + std::to_string(s["runs"].get<int>()) + " of " +
              std::to_string(co.last_seed - co.first_seed + 1) +
              " runs kept: the same command with --resume finishes it";
    line += " -> " + out_dir + "/summary.json (" + std::to_string(s["runs"].get<int>()) +
            " runs, " + std::to_string(s["failed"].get<int>()) + " failed, " +
            std::to_string(s["running"].get<int>()) + " running, " +
            std::to_string(s["missing"].get<int>()) + " missing)";
    std::printf("%s\n", line.c_str());
    if (r.stop_signal != 0) return 128 + r.stop_signal;
    return r.failed > 0 ? 1 : 0;
  } catch (const deckland::InputError& e) {
    std::cerr << "deckland_sim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "deckland_sim: " << e.what() << "\n";
    return 1;
  }
}
