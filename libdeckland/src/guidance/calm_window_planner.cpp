#include "deckland/guidance/calm_window_planner.h"

#include "guidance/format.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deckland {

using detail::fmt;

namespace {
// How long the calm window waits for a window: max_wait_confident_s while the heave is predicted
// with confidence (when it is the longer), max_wait_s otherwise, s.
double calmWindowWait(const CalmWindowParams& cw, bool heave_confident) {
  return cw.max_wait_confident_s > cw.max_wait_s && heave_confident ? cw.max_wait_confident_s
                                                                    : cw.max_wait_s;
}
}  // namespace

namespace transitions {
bool withinDeckLimits(double roll_rad, double pitch_rad, const StateMachineParams& p) {
  return std::abs(roll_rad) <= p.max_deck_roll_rad && std::abs(pitch_rad) <= p.max_deck_pitch_rad;
}
}  // namespace transitions

CalmWindowPlanner::CalmWindowPlanner(const LandingConfig& config)
    : cw_(config.calm_window), p_(config.landing) {}

void CalmWindowPlanner::reset(bool active, double now_s) {
  plan_ = CalmWindowPlan{};
  plan_.active = active;
  plan_.since_s = now_s;
}

std::vector<CalmWindowEvent> CalmWindowPlanner::takeEvents() {
  std::vector<CalmWindowEvent> out;
  out.swap(events_);
  return out;
}

CalmWindowDecision CalmWindowPlanner::decide(double now_s, const DeckState& deck,
                                             double rel_height_m, bool may) {
  CalmWindowPlan& w = plan_;
  if (!may && w.descending) {
    w.descending = false;
    w.planned = false;
    if (w.relaxed && w.replans < cw_.relaxed_replans) {
      ++w.replans;
      w.replan_until_s = now_s + cw_.search_s;
    }
  }
  if (!approachBrokenOff(now_s, deck)) retimeApproach(now_s, deck, rel_height_m);
  CalmWindowDecision d;
  d.go = may && allowsDescent(now_s, deck, rel_height_m);
  d.final_approach = w.descending && !w.fallback;
  d.touchdown_s = w.touchdown_s;
  d.speed_mps = approachSpeed(now_s, rel_height_m);
  return d;
}

bool CalmWindowPlanner::predictedLevel(const DeckState& deck, double t_s) const {
  const DeckPrediction r = deck.predict(DeckAxis::kRoll, t_s);
  const DeckPrediction q = deck.predict(DeckAxis::kPitch, t_s);
  return r.valid && q.valid && transitions::withinDeckLimits(r.value, q.value, p_);
}

bool CalmWindowPlanner::levelAtTouchdown(const DeckState& deck, double now_s) const {
  return plan_.active && plan_.descending && !plan_.fallback && cw_.level_at_touchdown &&
         predictedLevel(deck, std::max(plan_.touchdown_s, now_s));
}

double CalmWindowPlanner::approachSpeed(double now_s, double rel_height_m) const {
  const double speed = cw_.final_speed_mps;
  // meet_at_planned_time: the speed that brings the relative height to the cut height at t*.
  const double left_s = plan_.touchdown_s - now_s;
  if (cw_.meet_at_planned_time && plan_.descending && !plan_.fallback && left_s > 0.05) {
    const double v_meet = std::max(0.0, rel_height_m - p_.cut_height_m) / left_s;
    return std::clamp(v_meet, 0.75 * speed, cw_.max_meet_speed_ratio * speed);
  }
  return speed;
}

bool CalmWindowPlanner::allowsDescent(double now_s, const DeckState& deck, double rel_height_m) {
  CalmWindowPlan& w = plan_;
  if (!w.active || w.fallback || w.descending) return true;
  const CalmWindowParams& cw = cw_;
  const StateMachineParams& p = p_;
  const double now = now_s;
  // max_wait_confident_s: a longer wait while the search runs on a heave predicted with
  // confidence (as of the last step's search); max_wait_s otherwise.
  const double wait_s = calmWindowWait(cw, w.heave_confident);
  if (now - w.since_s > wait_s && cw.best_window_after_wait && !w.relaxed) {
    w.relaxed = true;
    note(now, "calm window: none within " + fmt(wait_s) + " s (" + w.note +
                  "): the best reachable taken");
  }
  // Relaxed, a time planned is waited for (until it is missed by more than refine_s), and an
  // interrupted final approach planned again for search_s; the fall-back comes when nothing was
  // admissible over the search_s after max_wait_s or after the interruption.
  const bool relaxed_plan_pending =
      w.relaxed &&
      ((w.planned && now <= w.first_touchdown_s + cw.refine_s) || now <= w.replan_until_s);
  const double deadline_s = wait_s + (w.relaxed ? cw.search_s : 0.0);
  if (now - w.since_s > deadline_s && !relaxed_plan_pending) {
    w.fallback = true;
    w.note = "no calm window within " + fmt(wait_s) + " s (" + w.note + ")";
    note(now, "calm window: fall-back (shaped): " + w.note);
    return true;
  }
  const double h_above_cut = std::max(0.0, rel_height_m - p.cut_height_m);
  const double t_desc = h_above_cut / cw.final_speed_mps;
  const double earliest = now + t_desc;
  if (w.planned && earliest > w.first_touchdown_s + cw.refine_s) w.planned = false;  // missed
  const double lo = w.planned ? std::max(earliest, w.first_touchdown_s - cw.refine_s) : earliest;
  const double hi = w.planned ? w.first_touchdown_s + cw.refine_s : earliest + cw.search_s;
  // The heave must be predicted with confidence over the final approach (to the earliest
  // touchdown): until it is, wait (the model learns meanwhile); roll and pitch enter the cost
  // only where they are predicted with confidence.
  auto confidentAt = [&](DeckAxis axis, double t) {
    return deck.confident(axis, std::max(t - deck.lastStamp(axis), 0.5));
  };
  if (!w.relaxed) w.heave_confident = confidentAt(DeckAxis::kHeave, earliest);
  if (!w.relaxed && !w.heave_confident) {
    w.planned = false;
    w.note = "waiting for the deck predictor (heave, " + fmt(earliest - now) + " s ahead)";
    if (now - w.since_s >= cw.confidence_wait_s) {  // shorter fall-back: no confidence soon
      w.fallback = true;
      w.note = "heave not predicted with confidence " + fmt(earliest - now) + " s ahead after " +
               fmt(cw.confidence_wait_s) + " s";
      note(now, "calm window: fall-back (shaped): " + w.note);
      return true;
    }
    return false;
  }
  const bool use_tilt = cw.tilt_without_confidence || (confidentAt(DeckAxis::kRoll, earliest) &&
                                                       confidentAt(DeckAxis::kPitch, earliest));
  // Where roll and pitch are predicted at the earliest touchdown, a later time whose tilt is not
  // predicted (a model whose horizon is shorter than the search) is no candidate: its J without
  // the tilt term would be lower than any with it.
  const bool tilt_predicted = use_tilt && deck.predict(DeckAxis::kRoll, earliest).valid &&
                              deck.predict(DeckAxis::kPitch, earliest).valid;
  double best_t = std::numeric_limits<double>::quiet_NaN();
  double best_j = std::numeric_limits<double>::infinity();
  for (double t = lo; t <= hi + 1e-9; t += cw.search_step_s) {
    const double j = windowCost(deck, t, use_tilt, tilt_predicted);
    if (j < best_j) {
      best_j = j;
      best_t = t;
    }
  }
  if (!std::isfinite(best_t)) {  // nothing admissible in reach: wait, search again next step
    w.planned = false;
    return false;
  }
  if (!w.planned && !w.relaxed && best_j > cw.max_cost) {  // nothing quiet enough: search again
    w.note = "no window with J <= " + fmt(cw.max_cost) + " in reach (best " + fmt(best_j) + ")";
    return false;
  }
  if (!w.planned) {
    w.planned = true;
    w.first_touchdown_s = best_t;
    w.waiting_for_pad = false;
  }
  w.touchdown_s = best_t;
  w.cost = best_j;
  if (earliest >= best_t - 0.5 * cw.search_step_s) {
    if (cw.recheck_at_start && !w.relaxed && best_j > cw.max_cost) {
      // The predictions refreshed since the plan: no longer quiet enough. Search again.
      w.planned = false;
      w.note = "the window planned rose to J " + fmt(best_j) + " > " + fmt(cw.max_cost) +
               " before its final approach";
      return false;
    }
    if (cw.start_with_pad_seen && !deck.pad_seen) {
      // Blind (the pad unseen for over pad_timeout_s): the error is the last observation's carried
      // by the state estimate, which drifts. Wait for the pad until t* is missed (refine_s).
      if (!w.waiting_for_pad) {
        w.waiting_for_pad = true;
        note(now, "calm window: the pad unseen for " + fmt(deck.pad_age_s) +
                      " s at the final approach's start: waiting for it");
      }
      return false;
    }
    w.waiting_for_pad = false;
    w.descending = true;
    w.logged_touchdown_s = best_t;
    w.use_tilt = use_tilt;
    w.need_tilt = tilt_predicted;
    note(now, "calm window: final approach for a touchdown at " + fmt(best_t) + " s (J " +
                  fmt(best_j) + (use_tilt ? ", heave and tilt" : ", heave only") + ")");
    return true;
  }
  return false;
}

double CalmWindowPlanner::windowCost(const DeckState& deck, double t_s, bool use_tilt,
                                     bool need_tilt) const {
  const CalmWindowParams& cw = cw_;
  const StateMachineParams& p = p_;
  constexpr double kNone = std::numeric_limits<double>::infinity();
  const DeckPrediction z = deck.predict(DeckAxis::kHeave, t_s);
  const DeckPrediction r = deck.predict(DeckAxis::kRoll, t_s);
  const DeckPrediction q = deck.predict(DeckAxis::kPitch, t_s);
  if (!z.valid) return kNone;
  if (need_tilt && !(r.valid && q.valid)) return kNone;
  double j = std::pow(z.rate / cw.speed_scale_mps, 2);
  if (use_tilt && r.valid && q.valid) {
    if (!transitions::withinDeckLimits(r.value, q.value, p)) return kNone;
    j += (r.value * r.value + q.value * q.value) / std::pow(cw.tilt_scale_rad, 2);
  }
  return j;
}

bool CalmWindowPlanner::approachBrokenOff(double now_s, const DeckState& deck) {
  const CalmWindowParams& cw = cw_;
  CalmWindowPlan& w = plan_;
  if (cw.approach_recheck_until_s <= 0.0 || !w.active || !w.descending || w.fallback || w.relaxed) {
    return false;
  }
  const double left_s = w.touchdown_s - now_s;
  if (left_s < cw.approach_recheck_until_s) return false;
  // The same terms as when it was planned, from the predictions refreshed since (a nearer
  // horizon: better predicted).
  const double j = windowCost(deck, w.touchdown_s, w.use_tilt, w.need_tilt);
  if (j <= cw.approach_max_cost) return false;
  ++w.broken_off;
  w.descending = false;
  w.planned = false;
  w.note = "the final approach broken off";
  note(now_s, "calm window: final approach broken off " + fmt(left_s) +
                  " s before its touchdown (J " +
                  (std::isfinite(j) ? fmt(j) : std::string("not admissible")) + " > " +
                  fmt(cw.approach_max_cost) + ")");
  return true;
}

void CalmWindowPlanner::retimeApproach(double now_s, const DeckState& deck, double rel_height_m) {
  const CalmWindowParams& cw = cw_;
  const StateMachineParams& p = p_;
  CalmWindowPlan& w = plan_;
  if (cw.approach_retime_until_s <= 0.0 || !w.active || !w.descending || w.fallback ||
      !cw.meet_at_planned_time) {
    return;
  }
  const double now = now_s;
  if (w.touchdown_s - now < cw.approach_retime_until_s) return;
  const double h = std::max(0.0, rel_height_m - p.cut_height_m);
  const double speed = cw.final_speed_mps;
  // The times the approach can meet from here: at its fastest and at its slowest speed.
  const double lo =
      std::max(now + h / (cw.max_meet_speed_ratio * speed), now + cw.approach_retime_until_s);
  const double hi = now + h / (0.75 * speed);
  double best_t = w.touchdown_s;
  double best_j = windowCost(deck, w.touchdown_s, w.use_tilt, w.need_tilt);
  // On a grid through t* (search_step_s), so that the candidates do not move with each step.
  const double step = cw.search_step_s;
  for (double k = std::ceil((lo - w.touchdown_s) / step - 1e-9);
       w.touchdown_s + k * step <= hi + 1e-9; k += 1.0) {
    if (k == 0.0) continue;
    const double t = w.touchdown_s + k * step;
    const double j = windowCost(deck, t, w.use_tilt, w.need_tilt);
    if (j < best_j) {
      best_j = j;
      best_t = t;
    }
  }
  if (best_t == w.touchdown_s) return;
  ++w.retimed;
  w.touchdown_s = best_t;
  w.cost = best_j;
  if (std::abs(best_t - w.logged_touchdown_s) >= cw.search_step_s) {
    w.logged_touchdown_s = best_t;
    note(now, "calm window: final approach retimed for a touchdown at " + fmt(best_t) + " s (J " +
                  fmt(best_j) + ")");
  }
}

}  // namespace deckland
