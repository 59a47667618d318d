// CalmWindowPlanner on a DeckEstimator fed a known heave: no plan without an active window, the
// wait for a confident prediction and its fall-back, the plan's t* at the least J, the final
// approach's start at t* less its duration, its speed, and an interruption.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "deckland/guidance/calm_window_planner.h"

using deckland::CalmWindowDecision;
using deckland::CalmWindowEvent;
using deckland::CalmWindowPlanner;
using deckland::DeckAxis;
using deckland::DeckEstimator;
using deckland::DeckState;
using deckland::LandingConfig;
using Eigen::Vector3d;

namespace {

constexpr double kDt = 0.02;

double deckZ(double t) { return 0.5 + 0.25 * std::sin(0.8 * t); }
double deckVz(double t) { return 0.2 * std::cos(0.8 * t); }

// One step of a deck heaving 0.25 m at 0.8 rad/s under a vehicle hovering at 3 m over the pad (the
// range and the pad seen).
void feedAt(DeckEstimator& e, double t) {
  {
    deckland::VehicleState v;
    v.stamp_s = t;
    v.position_w = Vector3d(0, 0, 3);
    deckland::PadObservation pad;
    pad.stamp_s = t;
    pad.valid = true;
    pad.position_w = Vector3d(0, 0, deckZ(t));
    deckland::RangeEstimate r;
    r.stamp_s = t;
    r.valid = true;
    r.stale = false;
    r.height_m = 3.0 - deckZ(t);
    r.velocity_mps = -deckVz(t);
    e.update(t, v, pad, r);
  }
}

// From 0 to span_s: the estimator at its end.
void feed(DeckEstimator& e, double span_s) {
  e.reset(0.0);
  for (double t = 0.0; t < span_s; t += kDt) feedAt(e, t);
}

bool anyEventWith(const std::vector<CalmWindowEvent>& events, const std::string& what) {
  for (const CalmWindowEvent& e : events) {
    if (e.text.find(what) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST(CalmWindowPlanner, WithoutAnActiveWindowTheDescentIsAllowed) {
  const LandingConfig c;
  DeckEstimator e(deckland::deckEstimatorConfig(c));
  e.reset(0.0);
  CalmWindowPlanner p(c);
  p.reset(false, 0.0);
  EXPECT_TRUE(p.allowsDescent(1.0, e.state(), 0.5));
  const CalmWindowDecision d = p.decide(1.0, e.state(), 0.5, true);
  EXPECT_TRUE(d.go);
  EXPECT_FALSE(d.final_approach);
  EXPECT_TRUE(p.takeEvents().empty());
}

TEST(CalmWindowPlanner, WaitsForAConfidentHeaveThenFallsBack) {
  LandingConfig c;
  c.calm_window.confidence_wait_s = 2.0;
  DeckEstimator e(deckland::deckEstimatorConfig(c));
  e.reset(0.0);  // no data: no model
  CalmWindowPlanner p(c);
  p.reset(true, 10.0);
  EXPECT_FALSE(p.allowsDescent(10.0, e.state(), 0.5));
  EXPECT_FALSE(p.plan().planned);
  EXPECT_EQ(p.plan().note.rfind("waiting for the deck predictor (heave, ", 0), 0u) << p.plan().note;
  EXPECT_FALSE(p.allowsDescent(11.9, e.state(), 0.5));
  EXPECT_TRUE(p.takeEvents().empty());
  // confidence_wait_s later: the shaped fall-back, noted.
  EXPECT_TRUE(p.allowsDescent(12.0, e.state(), 0.5));
  EXPECT_TRUE(p.plan().fallback);
  const auto events = p.takeEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_DOUBLE_EQ(events[0].stamp_s, 12.0);
  EXPECT_EQ(events[0].text.rfind("calm window: fall-back (shaped): heave not predicted", 0), 0u)
      << events[0].text;
  EXPECT_TRUE(p.takeEvents().empty());  // taken once
  EXPECT_TRUE(p.allowsDescent(12.1, e.state(), 0.5));
}

TEST(CalmWindowPlanner, PlansTheLeastCostThenStartsTheApproachInTimeForIt) {
  const LandingConfig c;
  const auto& cw = c.calm_window;
  DeckEstimator e(deckland::deckEstimatorConfig(c));
  feed(e, 80.0);
  const DeckState& deck = e.state();
  const double now0 = deck.stamp_s;
  ASSERT_TRUE(deck.confident(DeckAxis::kHeave, 2.0));
  CalmWindowPlanner p(c);
  p.reset(true, now0);
  const double h = 0.3;  // relative height: the approach takes (h - cut) / final_speed
  const double t_desc = (h - c.landing.cut_height_m) / cw.final_speed_mps;
  bool go = p.allowsDescent(now0, deck, h);
  ASSERT_TRUE(p.plan().planned) << p.plan().note;
  const double t_star = p.plan().first_touchdown_s;
  // t* is the least J on the search grid from the earliest touchdown on.
  const double earliest = now0 + t_desc;
  EXPECT_GE(t_star, earliest - 1e-9);
  EXPECT_LE(t_star, earliest + cw.search_s + 1e-9);
  EXPECT_DOUBLE_EQ(p.plan().cost, p.windowCost(deck, t_star, true, false));
  for (double t = earliest; t <= earliest + cw.search_s; t += cw.search_step_s) {
    EXPECT_GE(p.windowCost(deck, t, true, false), p.plan().cost) << t;
  }
  // The quiet moment of a sine is at its crest or trough: the deck nearly still.
  EXPECT_LT(std::abs(deck.predict(DeckAxis::kHeave, t_star).rate), 0.05);
  EXPECT_LE(p.plan().cost, cw.max_cost);
  // The approach starts when the earliest touchdown reaches t* (half a search step early at most),
  // t* refined meanwhile as the predictions refresh (within refine_s of the first).
  double started = std::numeric_limits<double>::quiet_NaN();
  for (double now = now0; now < t_star; now += kDt) {
    if (now > now0) feedAt(e, now);
    go = p.allowsDescent(now, deck, h);
    if (go) {
      started = now;
      break;
    }
  }
  ASSERT_FALSE(std::isnan(started));
  EXPECT_TRUE(p.plan().descending);
  EXPECT_GE(started + t_desc, p.plan().touchdown_s - 0.5 * cw.search_step_s - 1e-9);
  EXPECT_NEAR(p.plan().touchdown_s, t_star, cw.refine_s + 1e-9);
  EXPECT_TRUE(anyEventWith(p.takeEvents(), "calm window: final approach for a touchdown at "));
  // Its speed meets the cut height at t* (within [0.75, max_meet_speed_ratio] x final_speed_mps).
  const double left = p.plan().touchdown_s - started;
  const double meet = (h - c.landing.cut_height_m) / left;
  EXPECT_NEAR(
      p.approachSpeed(started, h),
      std::clamp(meet, 0.75 * cw.final_speed_mps, cw.max_meet_speed_ratio * cw.final_speed_mps),
      1e-12);
  EXPECT_DOUBLE_EQ(p.approachSpeed(p.plan().touchdown_s + 1.0, h), cw.final_speed_mps);
  // Descending, the descent stays allowed...
  const CalmWindowDecision d = p.decide(started + kDt, deck, h, true);
  EXPECT_TRUE(d.go);
  EXPECT_TRUE(d.final_approach);
  EXPECT_DOUBLE_EQ(d.touchdown_s, p.plan().touchdown_s);
  EXPECT_DOUBLE_EQ(d.speed_mps, p.approachSpeed(started + kDt, h));
  // ...until the landing withholds it: the approach is stopped and the plan dropped.
  const CalmWindowDecision stop = p.decide(started + 2 * kDt, deck, h, false);
  EXPECT_FALSE(stop.go);
  EXPECT_FALSE(stop.final_approach);
  EXPECT_FALSE(p.plan().descending);
  EXPECT_FALSE(p.plan().planned);
  // A new entry into landing starts a new plan.
  p.reset(true, started + 3 * kDt);
  EXPECT_FALSE(p.plan().planned);
  EXPECT_DOUBLE_EQ(p.plan().since_s, started + 3 * kDt);
}

TEST(CalmWindowPlanner, NothingQuietEnoughKeepsSearching) {
  LandingConfig c;
  c.calm_window.max_cost = 1e-9;  // no time is this quiet
  c.calm_window.max_wait_s = 100.0;
  DeckEstimator e(deckland::deckEstimatorConfig(c));
  feed(e, 80.0);
  CalmWindowPlanner p(c);
  p.reset(true, e.state().stamp_s);
  EXPECT_FALSE(p.allowsDescent(e.state().stamp_s, e.state(), 0.45));
  EXPECT_FALSE(p.plan().planned);
  EXPECT_EQ(p.plan().note.rfind("no window with J <= ", 0), 0u) << p.plan().note;
}

TEST(CalmWindowPlanner, DeckLimitsAndThePredictedLevel) {
  LandingConfig c;
  c.landing.max_deck_roll_rad = 0.05;
  c.landing.max_deck_pitch_rad = 0.05;
  EXPECT_TRUE(deckland::transitions::withinDeckLimits(0.05, -0.05, c.landing));
  EXPECT_FALSE(deckland::transitions::withinDeckLimits(0.051, 0.0, c.landing));
  EXPECT_FALSE(deckland::transitions::withinDeckLimits(std::nan(""), 0.0, c.landing));
  // No tilt model: never predicted level, and without a flown approach no level at touchdown.
  DeckEstimator e(deckland::deckEstimatorConfig(c));
  e.reset(0.0);
  CalmWindowPlanner p(c);
  p.reset(true, 0.0);
  EXPECT_FALSE(p.predictedLevel(e.state(), 1.0));
  EXPECT_FALSE(p.levelAtTouchdown(e.state(), 1.0));
}

TEST(CalmWindowPlanner, TheDeckEstimatorConfigComesFromTheLandingSections) {
  LandingConfig c;
  c.landing.approx_deck_height_m = 1.25;
  c.landing.align_exit_m = 0.4;
  c.landing.range_timeout_s = 0.7;
  c.range_filter.stale_timeout_s = 0.2;
  c.touchdown.range_agree_m = 0.3;
  const deckland::DeckEstimatorConfig d = deckland::deckEstimatorConfig(c);
  EXPECT_EQ(d.approx_deck_height_m, 1.25);
  EXPECT_EQ(d.over_pad_m, 0.4);
  EXPECT_EQ(d.range_timeout_s, 0.7);
  EXPECT_EQ(d.range_stale_timeout_s, 0.2);
  EXPECT_EQ(d.lift_off_height_m, 0.3);
  EXPECT_EQ(d.pad_timeout_s, c.landing.pad_timeout_s);
  EXPECT_EQ(d.landing_pad_timeout_s, c.landing.landing_pad_timeout_s);
  EXPECT_EQ(d.deck_height_tau_s, c.landing.deck_height_tau_s);
}
