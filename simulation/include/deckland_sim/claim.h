#pragma once
/// \file
/// \brief Claims on a campaign's seeds: DIR/seed_NNNNNN/claim, created exclusively (O_EXCL) by the
/// campaign that runs the seed, so that two campaigns or shards writing into one folder never run
/// a seed twice at once. A claim names its host, the campaign's process id and its start; the
/// campaign refreshes the file's modification time while the run goes on and removes it when the
/// run has ended. A claim is stale when its process is gone (same host) or when it was not
/// refreshed for the claim timeout (any host: a shared file system); a stale claim is taken over.

#include <string>

namespace deckland::sim {

/// What trying to claim a seed's folder gave.
enum class ClaimResult {
  claimed,  ///< this process holds the claim now
  taken,    ///< another live campaign holds it
};

/// This machine's host name (the claims' "host").
std::string hostName();

/// Claim seed folder `dir` (created if missing) for this process, taking over a stale claim
/// (see the file's comment) not refreshed for `timeout_s` seconds.
ClaimResult claimSeed(const std::string& dir, double timeout_s);

/// True when `dir` holds a claim that is not stale (the seed is being run).
bool claimIsLive(const std::string& dir, double timeout_s);

/// Refresh this process's claim on `dir` (its modification time), so that it does not go stale.
void refreshClaim(const std::string& dir);

/// Remove this process's claim on `dir` (the run has ended).
void releaseClaim(const std::string& dir);

}  // namespace deckland::sim
