#pragma once
/// \file
/// \brief The calm-window touchdown (landing.touchdown_timing: calm_window; CalmWindowParams):
/// from the deck's predicted motion (DeckState), the touchdown time t* whose predicted
/// J(t) = (v_deck,z / speed_scale_mps)^2 + (tilt / tilt_scale_rad)^2 is least, the wait for it,
/// the final approach's start and speed, its recheck and retiming, and what an interruption does.
///
/// The landing state asks it at each step of landing (decide()); its notes ("calm window: ...")
/// are taken by the state machine into its record as events (takeEvents()).

#include <string>
#include <vector>

#include "deckland/estimation/deck_estimator.h"
#include "deckland/guidance/params.h"

namespace deckland {

namespace transitions {
/// Roll and pitch within the landing's limits (NaN: unknown, never within).
bool withinDeckLimits(double roll_rad, double pitch_rad, const StateMachineParams& p);
}  // namespace transitions

/// The calm-window plan of the current landing attempt. Reset on each entry into landing.
struct CalmWindowPlan {
  bool active = false;      ///< in landing with the calm_window timing
  bool planned = false;     ///< a touchdown time is chosen
  bool descending = false;  ///< the final approach has started
  bool fallback = false;    ///< the paper's descent instead (reason in `note`)
  bool relaxed = false;     ///< past max_wait_s with best_window_after_wait: any J, any confidence
  /// At the last search, the heave predicted with confidence over the final approach (for
  /// max_wait_confident_s).
  bool heave_confident = false;
  double since_s = 0.0;            ///< the wait's start: this entry into landing, s
  double first_touchdown_s = 0.0;  ///< t* when first planned, s
  double touchdown_s = 0.0;        ///< t* now (within refine_s of the first), s
  double cost = 0.0;               ///< J(t*), dimensionless
  /// Relaxed: a final approach interrupted (deck not level, not aligned) is planned again, without
  /// the fall-back, until this time (interruption + search_s; calm_window.relaxed_replans), s.
  double replan_until_s = -1e300;
  int replans = 0;  ///< relaxed approaches planned again so far
  /// The planned start found the pad unseen (calm_window.start_with_pad_seen): waiting for it.
  bool waiting_for_pad = false;
  bool use_tilt = false;   ///< the approach's J has the tilt term (as planned)
  bool need_tilt = false;  ///< ... and a time without a tilt prediction was no candidate
  int broken_off =
      0;  ///< planned final approaches broken off (approach_recheck_until_s), this landing
  int retimed = 0;  ///< times t* was moved during a final approach (approach_retime_until_s)
  double logged_touchdown_s = 0.0;  ///< t* as last logged, s
  std::string note;
};

/// What the calm window allows at one step of landing.
struct CalmWindowDecision {
  bool go = false;              ///< the descent may go on (final approach, fall-back, or no plan)
  bool final_approach = false;  ///< the planned final approach (not the fall-back) is flown
  double touchdown_s = 0.0;     ///< t* of the plan, s
  /// The final approach's relative descent speed now (approachSpeed()), m/s; what eq. (5) of the
  /// final approach and of the fall-back is given.
  double speed_mps = 0.0;
};

/// A note of the planner, for the state machine's record.
struct CalmWindowEvent {
  double stamp_s = 0.0;
  std::string text;  ///< "calm window: ..."
};

class CalmWindowPlanner {
 public:
  explicit CalmWindowPlanner(const LandingConfig& config);

  /// A new plan at now_s: active (in landing with the calm_window timing) or not.
  void reset(bool active, double now_s);
  /// One step of landing, with `may` the landing's own leave to descend (deck level, aligned
  /// for touchdown, the range measured): an approach interrupted (not `may`) is stopped (relaxed:
  /// planned again, relaxed_replans), a flown one rechecked or retimed, and the descent allowed
  /// by allowsDescent() (asked only when `may`).
  CalmWindowDecision decide(double now_s, const DeckState& deck, double rel_height_m, bool may);
  /// Whether the descent may go on now: no plan, fallen back or descending; otherwise the search
  /// for t* (waiting for a confident heave prediction, for J <= max_cost, for the pad seen at the
  /// start), and true from the final approach's start at t* less the approach's duration.
  bool allowsDescent(double now_s, const DeckState& deck, double rel_height_m);
  /// calm_window.approach_recheck_until_s: a planned final approach whose refreshed J(t*) rose
  /// past approach_max_cost is broken off (the reason noted); false while it goes on.
  bool approachBrokenOff(double now_s, const DeckState& deck);
  /// calm_window.approach_retime_until_s: during a planned final approach, t* moved to the best J
  /// the approach can still meet (its speed within [0.75, max_meet_speed_ratio] x its own).
  void retimeApproach(double now_s, const DeckState& deck, double rel_height_m);
  /// J at t_s from the newest predictions; +inf where t_s is no candidate (the heave not modelled,
  /// the tilt over the landing's limits, or with need_tilt not modelled).
  double windowCost(const DeckState& deck, double t_s, bool use_tilt, bool need_tilt) const;
  /// The deck's predicted roll and pitch at t_s both valid and within the landing's limits.
  bool predictedLevel(const DeckState& deck, double t_s) const;
  /// calm_window.level_at_touchdown: a planned final approach is flown while the deck is
  /// predicted level at its touchdown time (or now, once past it).
  bool levelAtTouchdown(const DeckState& deck, double now_s) const;
  /// The final approach's relative descent speed (positive): final_speed_mps, or with
  /// meet_at_planned_time the speed that meets the cut height at t*, m/s.
  double approachSpeed(double now_s, double rel_height_m) const;

  const CalmWindowPlan& plan() const { return plan_; }
  /// The notes since the last call, in order.
  std::vector<CalmWindowEvent> takeEvents();

 private:
  void note(double stamp_s, const std::string& text) { events_.push_back({stamp_s, text}); }

  CalmWindowParams cw_;
  StateMachineParams p_;
  CalmWindowPlan plan_;
  std::vector<CalmWindowEvent> events_;
};

}  // namespace deckland
