#pragma once
/// \file
/// \brief One closed-loop landing: the world, the sensors at their rates and the pilot at the
/// control rate, on one fixed-step clock; its outcome (docs/architecture.md's outcome.json),
/// trajectory CSV, camera frames and plots.

#include <functional>
#include <map>
#include <optional>
#include <string>

#include "deckland_sim/pilot.h"
#include "deckland_sim/scenario.h"

namespace deckland::sim {

/// The state names of the outcome's `states` map (docs/architecture.md), always all present.
const std::vector<std::string>& outcomeStateNames();

/// How a landing ended, from ground truth.
struct Outcome {
  std::uint64_t seed = 0;
  bool landed = false;  ///< motors cut, resting on the pad, nothing unsafe happened
  bool unsafe = false;  ///< too fast, off the pad, tipped over, hit the sea or a non-gear contact
  std::optional<double> touchdown_error_m, touchdown_rel_vz_mps, touchdown_deck_tilt_deg,
      time_to_land_s, touchdown_time_s;
  /// Ground truth at the motor cut (the first control step the pilot asked for it): the landing
  /// gear's height above the deck, m; null without a cut.
  std::optional<double> cut_true_height_m;
  int aborts = 0;
  std::map<std::string, double> states;  ///< seconds in each state
  double sim_time_s = 0, wall_time_s = 0;
  std::string end_reason;   ///< landed, unsafe, time_limit
  std::string final_state;  ///< the pilot's state at the end of the run
  /// Ground truth at the end of the run: the landing gear's height above the deck surface (m) and
  /// the body's horizontal distance from the pad centre (m); with final_state, how a run that did
  /// not land ended (holding high above the deck, hovering, ...).
  double final_height_above_deck_m = 0, final_distance_from_pad_m = 0;
  std::vector<std::string> problems;  ///< why it is unsafe
  /// The pilot's state switches with their reasons (Pilot::transitions()).
  std::vector<std::string> transitions;
  /// The simulated autopilot interface's report (deck_sim's `~autopilot: mavros`), when there is
  /// one: outcome.json's `autopilot_events` and `autopilot`.
  std::optional<AutopilotReport> autopilot;
  // First contact with the deck, whether or not the landing succeeded.
  bool touched_deck = false;
  double contact_error_m = 0, contact_rel_vz_mps = 0, contact_deck_tilt_deg = 0;
  double landing_start_s = -1;  ///< first control step in a state other than initialization
  int frames_rendered = 0, frames_delivered = 0, ranges_delivered = 0;
  std::string scenario;
  Eigen::Vector2d pad_half_size_m =
      Eigen::Vector2d::Zero();  ///< the pad's extent / 2 (off-pad test)
};

/// Limits that make a touchdown unsafe.
struct SafetyLimits {
  double max_touchdown_speed_mps = 1.0;  ///< |relative vertical velocity| at first contact
};

struct WorldTruth;  // world.h

/// What a run keeps besides outcome.json: everything (trajectory, frames, plots), nothing, or
/// everything only when it did not land or was unsafe.
enum class Keep { all, outcome, failed };

struct RunOptions {
  std::string out_dir;  ///< "" writes nothing
  bool write_trajectory = true;
  bool plots = true;     ///< run the matplotlib script (Debian's /usr/bin/python3)
  int save_frames = -1;  ///< camera frames saved as PNG (-1: the scenario's camera_sim.save_frames)
  Keep keep = Keep::all;  ///< outcome: no trajectory, frames or plots; failed: removed if landed
  SafetyLimits limits;
  /// Called with the ground truth at every control step, before the pilot's step (for displays
  /// and the ROS node's ground-truth topics; never passed to the pilot).
  std::function<void(const WorldTruth&)> on_truth;
};

/// \brief Builds, once per process, the tables every run of `scenario`'s camera and pad shares:
/// the camera's distortion map (when the scenario renders) and the pad family's AprilTag decoding
/// table (~36 MB, 0.1-0.3 s for tag36h11). A campaign calls it before forking its workers, which
/// inherit both; a single run before its clock starts, so that `wall_time_s` is the flight's. A
/// file that cannot be read is left to the run, which fails with its error.
void prepareSharedTables(const Scenario& scenario);

/// Fly one landing of `scenario` (its seed) with the pilot `make_pilot` builds. Its wall time runs
/// from here; what prepareSharedTables() has not made is made inside it.
Outcome runLanding(const Scenario& scenario, const PilotFactory& make_pilot,
                   const RunOptions& options);

/// The outcome as the JSON text of outcome.json.
std::string outcomeJson(const Outcome& o);
/// Write text to path atomically (a temporary file renamed over it).
void writeFileAtomic(const std::string& path, const std::string& text);

/// A PilotFactory making the ScriptedPilot placeholder.
PilotFactory scriptedPilotFactory();

}  // namespace deckland::sim
