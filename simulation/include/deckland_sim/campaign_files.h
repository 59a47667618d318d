#pragma once
/// \file
/// \brief A campaign folder read back: the state of its seeds across every shard writing into it
/// (`deckland_sim --status`), and its outcomes collected into one file (DIR/outcomes.jsonl).

#include <cstdint>
#include <string>

namespace deckland::sim {

/// The seeds of first..last in a campaign folder, by state.
struct SeedStates {
  int done = 0;                ///< outcome.json present
  int running = 0;             ///< no outcome, a live claim (claim.h)
  int failed = 0;              ///< no outcome, no live claim, error.txt
  int missing = 0;             ///< none of these
  int landed = 0, unsafe = 0;  ///< among the done
};

SeedStates seedStates(const std::string& out_dir, std::uint64_t first_seed, std::uint64_t last_seed,
                      double claim_timeout_s = 600);

/// The seed range of a campaign folder: that of DIR/summary.json, else from the lowest to the
/// highest seed folder. False when there is neither.
bool campaignRange(const std::string& out_dir, std::uint64_t& first_seed, std::uint64_t& last_seed);

/// Write DIR/outcomes.jsonl (atomically): the outcome.json of each seed of first..last present,
/// in seed order, one JSON object a line. Returns the number of lines.
int collectOutcomes(const std::string& out_dir, std::uint64_t first_seed, std::uint64_t last_seed);

}  // namespace deckland::sim
