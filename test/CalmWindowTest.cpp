// Calm-window touchdown (landing.touchdown_timing: calm_window) on the point-mass closed loop of
// ClosedLoopWorld.h, against the paper's immediate descent on the same seeds; its parameters;
// the state machine's own deck predictor fed from the range and the pad observations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ClosedLoopWorld.h"
#include "deckland/input_error.h"

using deckland::LandingConfig;
using deckland::TouchdownTiming;
using Eigen::Vector2d;
using Eigen::Vector3d;

using namespace deckland_test;

namespace {

const std::string kMission = DECKLAND_SOURCE_DIR "/config/land.mission";
const std::string kConfig = DECKLAND_SOURCE_DIR "/config/landing.yaml";

LandingConfig config(TouchdownTiming timing) {
  LandingConfig c = deckland::loadLandingConfig(kConfig);
  c.landing.touchdown_timing = timing;
  return c;
}

// The deck here heaves with two sines and rolls and pitches with one each (ClosedLoopWorld.h).
Sea sea() {
  Sea s;
  s.omega_radps = 0.8;
  s.heave_pp_m = 0.5;
  s.tilt_amp_rad = 3.0 * M_PI / 180;
  return s;
}

// A broad-band tilt, as the simulator's sea: predicted 1-3 s ahead only roughly, so that the
// predictions change their mind as they refresh.
Sea broadSea() {
  Sea s = sea();
  s.tilt_amp_rad = 4.0 * M_PI / 180;
  s.tilt_components = 24;
  s.tilt_noise_rad = 0.02;  // the vision's per-frame noise
  return s;
}

double tiltAt(const Outcome& o) { return o.touchdown_tilt_rad; }

// The file's comparison: one seed flown with two configurations from (-6, 4, 0) m over the same
// sea, the pad starting at the origin.
std::pair<Outcome, Outcome> flyBoth(const Sea& s, unsigned seed, const LandingConfig& a,
                                    const LandingConfig& b) {
  return {fly(kMission, Vector3d(-6, 4, 0), s, Vector2d::Zero(), seed, a),
          fly(kMission, Vector3d(-6, 4, 0), s, Vector2d::Zero(), seed, b)};
}

}  // namespace

TEST(CalmWindowParams, ShippedFileHoldsTheDefaults) {
  const LandingConfig f = deckland::loadLandingConfig(kConfig);
  const LandingConfig d;
  EXPECT_EQ(f.landing.touchdown_timing, d.landing.touchdown_timing);
#define SAME(x) EXPECT_EQ(f.x, d.x) << #x
  SAME(deck_predictor.sample_period_s);
  SAME(deck_predictor.window_s);
  SAME(deck_predictor.min_window_s);
  SAME(deck_predictor.refit_period_s);
  SAME(deck_predictor.min_frequency_radps);
  SAME(deck_predictor.max_frequency_radps);
  SAME(deck_predictor.frequency_step_radps);
  SAME(deck_predictor.harmonics);
  SAME(deck_predictor.fit_weight_tau_s);
  SAME(deck_predictor.max_horizon_s);
  SAME(deck_predictor.max_gap_s);
  SAME(deck_predictor.error_tau_s);
  SAME(deck_predictor.min_checks);
  SAME(deck_predictor.max_error_ratio);
  SAME(deck_predictor.max_abs_heave_m);
  SAME(deck_predictor.max_abs_tilt_rad);
  SAME(deck_predictor.resonators);
  SAME(deck_predictor.resonator_frequency_step_radps);
  SAME(deck_predictor.resonator_min_damping);
  SAME(deck_predictor.resonator_max_damping);
  SAME(calm_window.final_speed_mps);
  SAME(calm_window.search_s);
  SAME(calm_window.search_step_s);
  SAME(calm_window.speed_scale_mps);
  SAME(calm_window.tilt_scale_rad);
  SAME(calm_window.refine_s);
  SAME(calm_window.max_wait_s);
  SAME(calm_window.deck_velocity_ff);
  SAME(calm_window.ff_lead_s);
  SAME(calm_window.confidence_wait_s);
  SAME(calm_window.measured_deck_velocity_ff);
  SAME(calm_window.measured_ff_max_age_s);
  SAME(calm_window.tilt_without_confidence);
  SAME(calm_window.max_cost);
  SAME(calm_window.meet_at_planned_time);
  SAME(calm_window.max_meet_speed_ratio);
  SAME(calm_window.approach_kp_velocity);
  SAME(calm_window.best_window_after_wait);
  SAME(calm_window.relaxed_replans);
  SAME(calm_window.level_at_touchdown);
  SAME(calm_window.recheck_at_start);
  SAME(calm_window.start_with_pad_seen);
  SAME(calm_window.wait_height_m);
  SAME(calm_window.wait_kp_velocity);
  SAME(calm_window.wait_height_max_error_m);
  SAME(calm_window.wait_height_settle_s);
  SAME(calm_window.max_wait_confident_s);
  SAME(calm_window.approach_recheck_until_s);
  SAME(calm_window.approach_max_cost);
  SAME(calm_window.approach_retime_until_s);
#undef SAME
}

TEST(CalmWindowParams, BadValuesAreRefusedWithTheirLine) {
  auto refusal = [](const std::string& text) {
    try {
      deckland::parseLandingConfig(text, "landing.yaml");
    } catch (const deckland::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(
      refusal("landing:\n  touchdown_timing: later\n")
          .find("landing.yaml:2: landing.touchdown_timing: expected immediate or calm_window"),
      std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  final_speed_mps: 0\n")
                .find("landing.yaml:2: calm_window.final_speed_mps"),
            std::string::npos);
  EXPECT_NE(
      refusal("deck_predictor:\n  harmonics: 0\n").find("landing.yaml:2: deck_predictor.harmonics"),
      std::string::npos);
  EXPECT_NE(refusal("deck_predictor:\n  resonators: 9\n")
                .find("landing.yaml:2: deck_predictor.resonators"),
            std::string::npos);
  EXPECT_NE(refusal("deck_predictor:\n  bogus: 1\n").find("deck_predictor.bogus: unknown key"),
            std::string::npos);
  // The window must be within the predictor's horizon when the calm window is on.
  EXPECT_NE(refusal("landing:\n  touchdown_timing: calm_window\ncalm_window:\n  search_s: 10\n")
                .find("calm_window.search_s"),
            std::string::npos);
  EXPECT_EQ(refusal("landing:\n  touchdown_timing: calm_window\n"), "");
  EXPECT_NE(refusal("calm_window:\n  confidence_wait_s: -1\n")
                .find("landing.yaml:2: calm_window.confidence_wait_s"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  measured_deck_velocity_ff: 2\n")
                .find("calm_window.measured_deck_velocity_ff"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  tilt_without_confidence: maybe\n")
                .find("calm_window.tilt_without_confidence"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  meet_at_planned_time: 1.5\n")
                .find("calm_window.meet_at_planned_time"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  max_cost: 0\n").find("landing.yaml:2: calm_window.max_cost"),
            std::string::npos);
  EXPECT_EQ(refusal("calm_window:\n  confidence_wait_s: 0\n"), "");
  EXPECT_NE(
      refusal("calm_window:\n  max_meet_speed_ratio: 0.9\n")
          .find("landing.yaml:2: calm_window.max_meet_speed_ratio: expected a value in [1, 2]"),
      std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  approach_kp_velocity: -0.1\n")
                .find("landing.yaml:2: calm_window.approach_kp_velocity"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  wait_height_max_error_m: 0\n")
                .find("landing.yaml:2: calm_window.wait_height_max_error_m"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  wait_height_settle_s: -1\n")
                .find("landing.yaml:2: calm_window.wait_height_settle_s"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  wait_kp_velocity: 11\n")
                .find("landing.yaml:2: calm_window.wait_kp_velocity: expected a value in [0, 10]"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  best_window_after_wait: 3\n")
                .find("calm_window.best_window_after_wait"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  level_at_touchdown: maybe\n")
                .find("landing.yaml:2: calm_window.level_at_touchdown: expected true or false"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  start_with_pad_seen: sometimes\n")
                .find("landing.yaml:2: calm_window.start_with_pad_seen: expected true or false"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  approach_retime_until_s: 0.05\n")
                .find("landing.yaml:2: calm_window.approach_retime_until_s: expected 0 (off) or a "
                      "value in [0.1, 5] s"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  max_wait_s: 10\n  max_wait_confident_s: 130\n")
                .find("landing.yaml:3: calm_window.max_wait_confident_s: expected a value in [0, "
                      "120] s (at or below max_wait_s: off)"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  max_wait_confident_s: -1\n")
                .find("calm_window.max_wait_confident_s"),
            std::string::npos);
  // A max_wait_s raised past max_wait_confident_s is not refused: the longer wait is then off.
  EXPECT_EQ(refusal("calm_window:\n  max_wait_s: 20\n  max_wait_confident_s: 15\n"), "");
  EXPECT_NE(
      refusal("calm_window:\n  wait_height_m: -0.1\n")
          .find(
              "landing.yaml:2: calm_window.wait_height_m: expected 0 (off) or a value in (0, 2] m"),
      std::string::npos);
  // Not between the cut and the landing heights: refused too, naming both.
  for (const char* h : {"0.05", "0.35", "0.5"}) {
    EXPECT_NE(refusal(std::string("calm_window:\n  wait_height_m: ") + h + "\n")
                  .find("calm_window.wait_height_m: expected 0 (off) or a value between "
                        "landing.cut_height_m and landing.landing_height_m"),
              std::string::npos)
        << h;
  }
  EXPECT_EQ(refusal("calm_window:\n  wait_height_m: 0.25\n"), "");
  // The default 0.25 m with landing_height_m lowered to it: refused, saying what to do.
  EXPECT_NE(
      refusal("landing:\n  landing_height_m: 0.25\n")
          .find("its default is 0.25 m: a landing_height_m at or below it needs wait_height_m "
                "lower, or 0"),
      std::string::npos);
  EXPECT_EQ(refusal("landing:\n  landing_height_m: 0.25\ncalm_window:\n  wait_height_m: 0\n"), "");
  EXPECT_NE(refusal("calm_window:\n  approach_recheck_until_s: 0.1\n")
                .find("landing.yaml:2: calm_window.approach_recheck_until_s: expected 0 (off) or a "
                      "value in [0.2, 5] s"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  approach_max_cost: -1\n")
                .find("landing.yaml:2: calm_window.approach_max_cost"),
            std::string::npos);
  EXPECT_NE(refusal("calm_window:\n  relaxed_replans: 11\n")
                .find("landing.yaml:2: calm_window.relaxed_replans: expected a count in [0, 10]"),
            std::string::npos);
  EXPECT_NE(
      refusal("calm_window:\n  measured_ff_max_age_s: 1.5\n")
          .find("landing.yaml:2: calm_window.measured_ff_max_age_s: expected a value in [0, 1] s"),
      std::string::npos);
  EXPECT_EQ(refusal("calm_window:\n  max_meet_speed_ratio: 1\n  approach_kp_velocity: 0\n"), "");
}

// Same seeds, same sea: the calm window lands every time the paper's law does; its touchdown speed
// is bounded (final_speed_mps plus the tracking error), so its worst touchdown is slower than the
// paper's worst, and it touches a more level deck (the median over the seeds).
TEST(CalmWindowClosedLoop, QuieterTouchdownsThanThePapersLawOnTheSameSeeds) {
  std::vector<double> vz_paper, vz_calm, tilt_paper, tilt_calm;
  int planned = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const LandingConfig paper = config(TouchdownTiming::kImmediate);
    const LandingConfig calm = config(TouchdownTiming::kCalmWindow);
    const auto [a, b] = flyBoth(sea(), seed, paper, calm);
    ASSERT_TRUE(a.landed) << seed;
    ASSERT_TRUE(b.landed) << seed;
    EXPECT_LE(b.aborts, a.aborts + 1) << seed;
    EXPECT_GT(b.min_height_before_cut_m, 0.0) << seed;
    EXPECT_LT(std::abs(b.touchdown_rel_vz_mps), calm.calm_window.final_speed_mps + 0.06) << seed;
    EXPECT_LT(b.touchdown_error_m, calm.landing.touchdown_align_m + 0.03) << seed;
    closedLoopLog(
        "seed %u: paper |vz| %.3f tilt %.2f deg t %.1f; calm |vz| %.3f tilt %.2f deg t %.1f\n",
        seed, std::abs(a.touchdown_rel_vz_mps), a.touchdown_tilt_rad * 180 / M_PI, a.time_s,
        std::abs(b.touchdown_rel_vz_mps), b.touchdown_tilt_rad * 180 / M_PI, b.time_s);
    vz_paper.push_back(std::abs(a.touchdown_rel_vz_mps));
    vz_calm.push_back(std::abs(b.touchdown_rel_vz_mps));
    tilt_paper.push_back(tiltAt(a));
    tilt_calm.push_back(tiltAt(b));
    // The attempt spent time waiting in landing for the window.
    planned += b.time_in[static_cast<std::size_t>(deckland::LandingState::kLanding)] >
               a.time_in[static_cast<std::size_t>(deckland::LandingState::kLanding)];
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  EXPECT_LT(*std::max_element(vz_calm.begin(), vz_calm.end()),
            0.8 * *std::max_element(vz_paper.begin(), vz_paper.end()));
  EXPECT_LT(median(tilt_calm), 0.8 * median(tilt_paper));
  EXPECT_GE(planned, 4);
}

// A predictor that is never trusted (min_checks out of reach): the calm window waits
// max_wait_s at landing_height_m for it, then descends without a confident window, and lands.
TEST(CalmWindowClosedLoop, DescendsAfterMaxWaitWhenThePredictorIsNotConfident) {
  LandingConfig c = config(TouchdownTiming::kCalmWindow);
  c.deck_predictor.min_checks = 10000;
  const Outcome calm = fly(kMission, Vector3d(-6, 4, 0), sea(), Vector2d::Zero(), 3, c);
  const Outcome paper = fly(kMission, Vector3d(-6, 4, 0), sea(), Vector2d::Zero(), 3,
                            config(TouchdownTiming::kImmediate));
  ASSERT_TRUE(calm.landed);
  ASSERT_TRUE(paper.landed);
  EXPECT_EQ(calm.aborts, 0);
  EXPECT_GT(calm.time_s, paper.time_s + 0.8 * c.calm_window.max_wait_s);
  EXPECT_LT(std::abs(calm.touchdown_rel_vz_mps), c.landing.max_touchdown_speed_mps);
  EXPECT_GT(calm.min_height_before_cut_m, 0.0);
}

// A deck too tilted for landing nearly all the time (12 degrees against the 5 degree limit): the
// calm window finds no admissible moment that holds, never cuts the motors, and the state machine
// gives up after max_aborts as with the paper's law.
TEST(CalmWindowClosedLoop, NeverCutsOnADeckTooTilted) {
  Sea s = sea();
  s.tilt_amp_rad = 12.0 * M_PI / 180;
  s.omega_radps = 1.3;
  const LandingConfig c = config(TouchdownTiming::kCalmWindow);
  const Outcome o = fly(kMission, Vector3d(-6, 4, 0), s, Vector2d::Zero(), 31, c, 400);
  EXPECT_FALSE(o.landed);
  EXPECT_TRUE(o.gave_up);
  EXPECT_EQ(o.aborts, c.landing.max_aborts);
  EXPECT_GT(o.min_height_before_cut_m, 0.0);
}

namespace {
int countLog(const Outcome& o, const std::string& what) {
  int n = 0;
  for (const auto& t : o.log) n += t.reason.find(what) != std::string::npos;
  return n;
}
}  // namespace

// Shorter fall-back (confidence_wait_s): a predictor never trusted makes the calm window fall back
// after confidence_wait_s, not after max_wait_s; the fall-back is written to the log.
TEST(CalmWindowClosedLoop, FallsBackAfterConfidenceWaitWhenThePredictorIsNotConfident) {
  LandingConfig slow = config(TouchdownTiming::kCalmWindow);
  slow.deck_predictor.min_checks = 10000;
  slow.calm_window.best_window_after_wait = false;  // the fall-back itself, not the best reachable
  LandingConfig quick = slow;
  quick.calm_window.confidence_wait_s = 1.0;
  const auto [a, b] = flyBoth(sea(), 3, slow, quick);
  ASSERT_TRUE(a.landed);
  ASSERT_TRUE(b.landed);
  EXPECT_EQ(countLog(a, "calm window: fall-back (shaped): no calm window within"), 1);
  EXPECT_EQ(countLog(b, "calm window: fall-back (shaped): heave not predicted with confidence"), 1);
  EXPECT_EQ(countLog(b, "calm window: final approach for"), 0);
  EXPECT_LT(b.time_s, a.time_s - 0.5 * slow.calm_window.max_wait_s);
  EXPECT_GT(b.min_height_before_cut_m, 0.0);
}

// The fall-back (shaped) with the measured deck velocity fed forward: with a predictor never
// trusted, every touchdown still meets the deck within 0.08 m/s of final_speed_mps.
TEST(CalmWindowClosedLoop, ShapedFallBackMeetsTheDeckAtTheFinalSpeed) {
  LandingConfig shaped = config(TouchdownTiming::kCalmWindow);
  shaped.deck_predictor.min_checks = 10000;
  shaped.calm_window.confidence_wait_s = 0.0;
  ASSERT_TRUE(shaped.calm_window.measured_deck_velocity_ff);  // the default
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const Outcome b = fly(kMission, Vector3d(-6, 4, 0), sea(), Vector2d::Zero(), seed, shaped);
    ASSERT_TRUE(b.landed) << seed;
    EXPECT_EQ(countLog(b, "calm window: fall-back (shaped)"), 1 + b.aborts) << seed;
    EXPECT_GT(b.min_height_before_cut_m, 0.0) << seed;
    EXPECT_LT(std::abs(b.touchdown_rel_vz_mps), shaped.calm_window.final_speed_mps + 0.08) << seed;
    closedLoopLog("seed %u: shaped fall-back |vz| %.3f\n", seed, std::abs(b.touchdown_rel_vz_mps));
  }
}

// tilt_without_confidence: roll and pitch enter the cost as soon as they are modelled, so the
// final approach is planned on heave and tilt (the log says which), and it still lands.
TEST(CalmWindowClosedLoop, TiltWithoutConfidencePlansOnHeaveAndTilt) {
  LandingConfig c = config(TouchdownTiming::kCalmWindow);
  c.calm_window.tilt_without_confidence = true;
  c.deck_predictor.max_error_ratio = 10.0;  // heave trusted as soon as scored, tilt never needed
  const Outcome o = fly(kMission, Vector3d(-6, 4, 0), sea(), Vector2d::Zero(), 2, c);
  ASSERT_TRUE(o.landed);
  EXPECT_GE(countLog(o, "calm window: final approach for"), 1);
  EXPECT_EQ(countLog(o, "heave only"), 0);
  EXPECT_GE(countLog(o, "heave and tilt"), 1);
}

// max_cost: a window is taken only when its J is at most max_cost. Out of reach (1e-9), the
// calm window never plans a final approach, falls back after max_wait_s and lands.
TEST(CalmWindowClosedLoop, NoWindowAboveMaxCost) {
  LandingConfig c = config(TouchdownTiming::kCalmWindow);
  c.calm_window.max_cost = 1e-9;
  c.calm_window.best_window_after_wait = false;  // the fall-back itself, not the best reachable
  const Outcome o = fly(kMission, Vector3d(-6, 4, 0), sea(), Vector2d::Zero(), 4, c);
  ASSERT_TRUE(o.landed);
  EXPECT_EQ(countLog(o, "calm window: final approach for"), 0);
  EXPECT_EQ(countLog(o, "calm window: fall-back (shaped): no calm window within"), 1 + o.aborts);
  EXPECT_GE(countLog(o, "no window with J <= 1e-09"), 1 + o.aborts);
}

// meet_at_planned_time: the final approach adjusts its speed to reach the cut height at the planned
// t*; over the same seeds the motor cut comes closer to the last t* planned than with the
// constant final speed.
TEST(CalmWindowClosedLoop, MeetAtPlannedTimeCutsCloserToTheChosenMoment) {
  auto lastPlanned = [](const Outcome& o) {
    double t = std::numeric_limits<double>::quiet_NaN();
    const std::string key = "final approach for a touchdown at ";
    for (const auto& tr : o.log) {
      const auto at = tr.reason.find(key);
      if (at != std::string::npos) t = std::stod(tr.reason.substr(at + key.size()));
    }
    return t;
  };
  LandingConfig constant = config(TouchdownTiming::kCalmWindow);
  constant.calm_window.meet_at_planned_time = false;
  // This point mass arrives late (it follows its setpoint without a velocity feed-forward): the
  // meeting speed may go up to 1.25 x final_speed_mps here (the default, 1.0, only slows down).
  constant.calm_window.max_meet_speed_ratio = 1.25;
  LandingConfig meet = constant;
  meet.calm_window.meet_at_planned_time = true;
  double miss_constant = 0.0, miss_meet = 0.0;
  int n = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const auto [a, b] = flyBoth(sea(), seed, constant, meet);
    ASSERT_TRUE(a.landed) << seed;
    ASSERT_TRUE(b.landed) << seed;
    EXPECT_GT(b.min_height_before_cut_m, 0.0) << seed;
    EXPECT_LT(std::abs(b.touchdown_rel_vz_mps), 1.25 * meet.calm_window.final_speed_mps + 0.06)
        << seed;
    const double ta = lastPlanned(a), tb = lastPlanned(b);
    if (!std::isfinite(ta) || !std::isfinite(tb)) continue;  // fell back: no t*
    miss_constant += std::abs(a.time_s - ta);
    miss_meet += std::abs(b.time_s - tb);
    ++n;
    closedLoopLog("seed %u: cut - t*: constant %+.2f s, meet %+.2f s\n", seed, a.time_s - ta,
                  b.time_s - tb);
  }
  ASSERT_GE(n, 4);
  EXPECT_LT(miss_meet, miss_constant);
}

// best_window_after_wait: with max_cost out of reach, after max_wait_s the best reachable time
// is taken (the log says so) and flown as a planned final approach, not the fall-back; it lands,
// with the touchdown speed of a planned approach.
TEST(CalmWindowClosedLoop, BestWindowAfterWaitInsteadOfTheFallBack) {
  LandingConfig c = config(TouchdownTiming::kCalmWindow);
  c.calm_window.max_cost = 1e-9;
  c.calm_window.best_window_after_wait = true;
  c.calm_window.search_s = 3.4;  // t* may lie past max_wait_s + search_s: it is still waited for
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const Outcome o = fly(kMission, Vector3d(-6, 4, 0), sea(), Vector2d::Zero(), seed, c);
    ASSERT_TRUE(o.landed) << seed;
    EXPECT_EQ(countLog(o, "calm window: fall-back"), 0) << seed;
    EXPECT_EQ(countLog(o, "the best reachable taken"), 1 + o.aborts) << seed;
    EXPECT_GE(countLog(o, "calm window: final approach for"), 1 + o.aborts) << seed;
    EXPECT_GT(o.time_in[static_cast<std::size_t>(deckland::LandingState::kLanding)],
              c.calm_window.max_wait_s)
        << seed;
    EXPECT_LT(std::abs(o.touchdown_rel_vz_mps), c.calm_window.final_speed_mps + 0.06) << seed;
    EXPECT_GT(o.min_height_before_cut_m, 0.0) << seed;
  }
}

// best_window_after_wait, a final approach interrupted after the deadline (here the deck tilts
// past a tight max_deck_roll_rad / max_deck_pitch_rad during the approach): with relaxed_replans
// it is planned again for search_s rather than turned into the fall-back at once (which touches
// down at whatever tilt comes). Both runs of a seed are the same until that interruption, so the
// fall-back never comes sooner with it, and on some seeds later or not at all.
TEST(CalmWindowClosedLoop, RelaxedApproachInterruptedIsPlannedAgain) {
  LandingConfig once = config(TouchdownTiming::kCalmWindow);
  once.calm_window.level_at_touchdown = false;  // the deck tilted now interrupts the approach
  once.calm_window.max_cost = 1e-9;             // never quiet enough: always the relaxed plan
  once.calm_window.best_window_after_wait = true;
  once.landing.max_deck_roll_rad = once.landing.max_deck_pitch_rad = 2.6 * M_PI / 180;  // of 3°
  // The wait at landing_height_m (not the default 0.25 m): a 1.9 s approach, long enough for the
  // deck to tilt past the limit during it (the premise; from 0.25 m it seldom does).
  once.calm_window.wait_height_m = 0.0;
  LandingConfig never = once;
  never.calm_window.relaxed_replans = 0;
  auto firstFallBack = [](const Outcome& o) {
    for (const auto& t : o.log) {
      if (t.reason.find("calm window: fall-back") != std::string::npos) return t.stamp_s;
    }
    return std::numeric_limits<double>::infinity();
  };
  int later = 0;
  for (unsigned seed = 1; seed <= 7; ++seed) {
    const auto [a, b] = flyBoth(sea(), seed, once, never);
    closedLoopLog("seed %u: first fall-back at %.2f s with one re-plan, %.2f s without\n", seed,
                  firstFallBack(a), firstFallBack(b));
    ASSERT_TRUE(a.landed) << seed;
    ASSERT_TRUE(b.landed) << seed;
    EXPECT_GT(a.min_height_before_cut_m, 0.0) << seed;
    EXPECT_GE(firstFallBack(a), firstFallBack(b)) << seed;
    later += firstFallBack(a) > firstFallBack(b) + 0.1;
  }
  EXPECT_GE(later, 2);
}

// level_at_touchdown, a steep and fast sea (6° of roll and pitch at 1.3 rad/s: level within 5°
// for less than the 2 s final approach takes). Judged on the tilt now, the planned approaches
// are interrupted, the fall-back's slower one too, and 3 of these 4 seeds never land (3 aborts
// each, measured when the calm window became the default); judged on the tilt predicted at
// the planned touchdown, each seed lands on its first or second planned approach, sooner, on a
// level deck, without an abort.
TEST(CalmWindowClosedLoop, PlannedApproachGoesOnWhileTheDeckIsPredictedLevelAtTouchdown) {
  Sea steep = sea();
  steep.omega_radps = 1.3;
  steep.tilt_amp_rad = 6.0 * M_PI / 180;
  LandingConfig at_touchdown = config(TouchdownTiming::kCalmWindow);
  ASSERT_TRUE(at_touchdown.calm_window.level_at_touchdown);  // the default
  // The final approach from 0.35 m (written out: the premise of this test): 1.9 s, longer than
  // the deck stays level; from 0.25 m it is 1.1 s, and judged on the tilt now it lands as well.
  // So the wait at landing_height_m too, with the gain of eq. (5) (not the defaults'
  // calm_window.wait_height_m 0.25 and wait_kp_velocity 0.5).
  at_touchdown.landing.landing_height_m = 0.35;
  at_touchdown.calm_window.wait_height_m = 0.0;
  at_touchdown.calm_window.wait_kp_velocity = 1.0;
  LandingConfig now = at_touchdown;
  now.calm_window.level_at_touchdown = false;
  int not_landed_now = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const auto [a, b] = flyBoth(steep, seed, at_touchdown, now);
    closedLoopLog(
        "seed %u: predicted level: landed %d, %d aborts, %d approaches, %d fall-backs, "
        "tilt %.2f deg, landing %.1f s; level now: landed %d, %d aborts, %d approaches, "
        "%d fall-backs, landing %.1f s\n",
        seed, a.landed, a.aborts, countLog(a, "calm window: final approach for"),
        countLog(a, "calm window: fall-back"), tiltAt(a) * 180 / M_PI,
        a.time_in[static_cast<std::size_t>(deckland::LandingState::kLanding)], b.landed, b.aborts,
        countLog(b, "calm window: final approach for"), countLog(b, "calm window: fall-back"),
        b.time_in[static_cast<std::size_t>(deckland::LandingState::kLanding)]);
    ASSERT_TRUE(a.landed) << seed;
    EXPECT_EQ(a.aborts, 0) << seed;
    EXPECT_EQ(countLog(a, "calm window: fall-back"), 0) << seed;
    EXPECT_LE(countLog(a, "calm window: final approach for"), 2) << seed;
    EXPECT_LT(tiltAt(a), at_touchdown.landing.max_deck_roll_rad) << seed;
    EXPECT_GT(a.min_height_before_cut_m, 0.0) << seed;
    EXPECT_GT(b.min_height_before_cut_m, 0.0) << seed;
    const auto landing = static_cast<std::size_t>(deckland::LandingState::kLanding);
    EXPECT_LT(a.time_in[landing], b.time_in[landing]) << seed;
    not_landed_now += !b.landed;
  }
  EXPECT_GE(not_landed_now, 2);
}

// max_meet_speed_ratio and approach_kp_velocity: a final approach that never speeds up past
// final_speed_mps to meet t*, with half the gain on the lagging relative velocity, commands a
// slower descent relative to the deck at its fastest than the second round's 1.25 x and gain 1,
// on each seed. (What that does to the touchdown speed depends on the autopilot: it is measured
// in the simulator, docs/results.md; this point mass follows its setpoint without one.)
TEST(CalmWindowClosedLoop, GentlerApproachCommandsASlowerDescent) {
  LandingConfig before = config(TouchdownTiming::kCalmWindow);
  before.calm_window.max_meet_speed_ratio = 1.25;
  before.calm_window.approach_kp_velocity = 1.0;
  LandingConfig gentle = before;
  gentle.calm_window.max_meet_speed_ratio = 1.0;
  gentle.calm_window.approach_kp_velocity = 0.5;
  int planned = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const auto [a, b] = flyBoth(sea(), seed, before, gentle);
    ASSERT_TRUE(a.landed) << seed;
    ASSERT_TRUE(b.landed) << seed;
    EXPECT_GT(b.min_height_before_cut_m, 0.0) << seed;
    closedLoopLog("seed %u: fastest commanded relative descent before %.3f, gentle %.3f m/s\n",
                  seed, a.max_approach_command_mps, b.max_approach_command_mps);
    if (a.max_approach_command_mps == 0 || b.max_approach_command_mps == 0) continue;  // fell back
    ++planned;
    EXPECT_LT(b.max_approach_command_mps, a.max_approach_command_mps) << seed;
  }
  EXPECT_GE(planned, 4);
}

// measured_deck_velocity_ff across an uncompensated range latency: the shaped fall-back (no
// confident prediction) feeds forward the deck velocity measured, the vehicle's velocity at the
// time of the relative velocity, only while that is at most measured_ff_max_age_s old. With
// 150 ms of latency it is never fed (the flight is the same as with the key off); with none it is
// (the flight differs), and both land.
TEST(CalmWindowClosedLoop, MeasuredDeckVelocityIsNotFedForwardAcrossAnUncompensatedLatency) {
  LandingConfig on = config(TouchdownTiming::kCalmWindow);
  on.deck_predictor.min_checks = 10000;  // never confident: the measured feed-forward throughout
  on.calm_window.confidence_wait_s = 0.0;
  LandingConfig off = on;
  off.calm_window.measured_deck_velocity_ff = false;
  for (const double latency_s : {0.0, 0.15}) {
    Sea s = sea();
    s.range_latency_s = latency_s;
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const auto [a, b] = flyBoth(s, seed, on, off);
      ASSERT_TRUE(a.landed) << latency_s << " " << seed;
      ASSERT_TRUE(b.landed) << latency_s << " " << seed;
      EXPECT_GT(a.min_height_before_cut_m, 0.0) << latency_s << " " << seed;
      if (latency_s > on.calm_window.measured_ff_max_age_s) {
        EXPECT_EQ(a.time_s, b.time_s) << seed;
        EXPECT_EQ(a.touchdown_rel_vz_mps, b.touchdown_rel_vz_mps) << seed;
      } else {
        EXPECT_NE(a.touchdown_rel_vz_mps, b.touchdown_rel_vz_mps) << seed;
      }
    }
  }
}

namespace {
// The J of each final approach started before the window was relaxed (the best reachable taken
// after max_wait_s) or the attempt aborted, from the log's "final approach ... (J v, ...)".
std::vector<double> plannedStartCosts(const Outcome& o) {
  std::vector<double> j;
  bool landing = false;
  for (const auto& t : o.log) {
    if (t.reason.find("the best reachable taken") != std::string::npos) break;
    if (landing && t.to != deckland::LandingState::kLanding) break;  // the attempt ended
    landing = t.to == deckland::LandingState::kLanding;
    const std::size_t at = t.reason.find("calm window: final approach for a touchdown at");
    if (at == std::string::npos) continue;
    const std::size_t k = t.reason.find("(J ", at);
    if (k != std::string::npos) j.push_back(std::stod(t.reason.substr(k + 3)));
  }
  return j;
}
}  // namespace

// recheck_at_start: the J of the window planned is checked again when its final approach is to
// start; a plan whose J rose past max_cost as the predictions refreshed is dropped and searched
// again. On the steep sea every approach started before the relaxed window had J <= max_cost;
// without it some start above (what the test would miss if the recheck did nothing).
TEST(CalmWindowClosedLoop, RecheckAtStartDropsAWindowNoLongerQuiet) {
  const Sea broad = broadSea();
  LandingConfig on = config(TouchdownTiming::kCalmWindow);
  on.calm_window.recheck_at_start = true;
  LandingConfig off = on;
  off.calm_window.recheck_at_start = false;
  int above_off = 0, starts_on = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const auto [a, b] = flyBoth(broad, seed, on, off);
    ASSERT_TRUE(a.landed) << seed;
    ASSERT_TRUE(b.landed) << seed;
    EXPECT_GT(a.min_height_before_cut_m, 0.0) << seed;
    for (double j : plannedStartCosts(a)) {
      EXPECT_LE(j, on.calm_window.max_cost * 1.0001) << seed;
      ++starts_on;
    }
    for (double j : plannedStartCosts(b)) above_off += j > off.calm_window.max_cost * 1.0001;
    closedLoopLog(
        "seed %u: recheck: %zu planned starts, tilt %.2f deg; without: %zu, tilt %.2f deg\n", seed,
        plannedStartCosts(a).size(), tiltAt(a) * 180 / M_PI, plannedStartCosts(b).size(),
        tiltAt(b) * 180 / M_PI);
  }
  EXPECT_GE(starts_on, 2);
  EXPECT_GE(above_off, 1);
}

// start_with_pad_seen: no planned final approach starts while the camera has not seen the pad for
// over pad_timeout_s (blind, the horizontal error is the state estimate's drift); the plan waits
// for the pad. A 2 s camera outage in landing (shorter than landing_pad_timeout_s: no abort), at
// offsets spread over the plans' starts: without the key some approaches start in it.
TEST(CalmWindowClosedLoop, FinalApproachStartsOnlyWithThePadSeen) {
  LandingConfig on = config(TouchdownTiming::kCalmWindow);
  ASSERT_TRUE(on.calm_window.start_with_pad_seen);  // the default
  on.landing.landing_height_m = 0.35;  // written out: the outages were set for the plans' starts
  on.calm_window.wait_height_m = 0.0;  // likewise the wait there (the low wait lands sooner)
  LandingConfig off = on;
  off.calm_window.start_with_pad_seen = false;
  const double camera_latency_s = 0.03;  // ClosedLoopWorld's
  // Approach starts inside the outage once the last observation is older than pad_timeout_s.
  auto blindStarts = [&](const Outcome& o, const Sea& s) {
    int n = 0;
    if (o.camera_outage_from_s < 0) return n;
    const double from = o.camera_outage_from_s + camera_latency_s + on.landing.pad_timeout_s + 0.05;
    const double to = o.camera_outage_from_s + s.camera_outage_s;
    for (const auto& t : o.log) {
      n += t.reason.find("calm window: final approach for") != std::string::npos &&
           t.stamp_s > from && t.stamp_s < to;
    }
    return n;
  };
  int blind_off = 0, waited = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    Sea s = sea();
    s.camera_outage_after_landing_s = 3.5 + 0.25 * seed;  // the plans start about 5.5 s in
    s.camera_outage_s = 2.0;
    const auto [a, b] = flyBoth(s, seed, on, off);
    ASSERT_TRUE(a.landed) << seed;
    ASSERT_TRUE(b.landed) << seed;
    ASSERT_GE(a.camera_outage_from_s, 0.0) << seed;
    EXPECT_GT(a.min_height_before_cut_m, 0.0) << seed;
    EXPECT_EQ(blindStarts(a, s), 0) << seed;
    EXPECT_EQ(countLog(b, "waiting for it"), 0) << seed;
    blind_off += blindStarts(b, s);
    waited += countLog(a, "at the final approach's start: waiting for it");
    closedLoopLog(
        "seed %u: outage from %.2f s; with the key: %d waits, landed %.1f s; without: "
        "%d blind starts, landed %.1f s\n",
        seed, a.camera_outage_from_s, countLog(a, "at the final approach's start: waiting for it"),
        a.time_s, blindStarts(b, s), b.time_s);
  }
  EXPECT_GE(blind_off, 1);
  EXPECT_GE(waited, 1);
}

// On the broad-band sea, seeds 1-8, each flown with a key on and off: both land on every seed,
// with the key safely (above the deck before the cut, slower than max_touchdown_speed_mps), and
// the key's log line `what` is never in the runs without it. Returns how often it is in the runs
// with it.
namespace {
int logLinesOnlyWithTheKey(const LandingConfig& on, const LandingConfig& off,
                           const std::string& what) {
  const int kSeeds = 8;
  int n = 0;
  double tilt_on = 0, tilt_off = 0;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const auto [a, b] = flyBoth(broadSea(), seed, on, off);
    EXPECT_TRUE(a.landed) << seed;
    EXPECT_TRUE(b.landed) << seed;
    if (!a.landed || !b.landed) continue;
    EXPECT_GT(a.min_height_before_cut_m, 0.0) << seed;
    EXPECT_LT(std::abs(a.touchdown_rel_vz_mps), on.landing.max_touchdown_speed_mps) << seed;
    EXPECT_EQ(countLog(b, what), 0) << seed;
    n += countLog(a, what);
    tilt_on += tiltAt(a) / kSeeds;
    tilt_off += tiltAt(b) / kSeeds;
    closedLoopLog(
        "seed %u: '%s' %d times, tilt %.2f deg, |rel vz| %.3f m/s, %.1f s; without: "
        "tilt %.2f deg, %.3f m/s, %.1f s\n",
        seed, what.c_str(), countLog(a, what), tiltAt(a) * 180 / M_PI,
        std::abs(a.touchdown_rel_vz_mps), a.time_s, tiltAt(b) * 180 / M_PI,
        std::abs(b.touchdown_rel_vz_mps), b.time_s);
  }
  closedLoopLog("mean tilt %.2f deg against %.2f\n", tilt_on * 180 / M_PI, tilt_off * 180 / M_PI);
  return n;
}
}  // namespace

// approach_recheck_until_s: on the broad-band sea, the J(t*) refreshed during a planned final
// approach rises past approach_max_cost on some seeds, and the approach is broken off (and planned
// again); without the key none is. Both land safely on every seed.
TEST(CalmWindowClosedLoop, ApproachRecheckBreaksOffAnApproachNoLongerQuiet) {
  LandingConfig on = config(TouchdownTiming::kCalmWindow);
  on.calm_window.approach_recheck_until_s = 0.8;
  on.calm_window.approach_max_cost = 1.0;
  LandingConfig off = on;
  off.calm_window.approach_recheck_until_s = 0.0;
  EXPECT_GE(logLinesOnlyWithTheKey(on, off, "final approach broken off"), 1);
}

// approach_retime_until_s: on the broad-band sea the refreshed predictions move the least J
// within the approach's reach, and t* follows (logged); without the key it never moves. Both land
// on every seed, no faster than the approach allows.
TEST(CalmWindowClosedLoop, ApproachRetimedToTheRefreshedWindow) {
  const LandingConfig on = config(TouchdownTiming::kCalmWindow);
  ASSERT_EQ(on.calm_window.approach_retime_until_s, 0.3);  // the default
  LandingConfig off = on;
  off.calm_window.approach_retime_until_s = 0.0;
  EXPECT_GE(logLinesOnlyWithTheKey(on, off, "final approach retimed"), 1);
}

// The resonator tilt model in the loop: on the broad-band sea the filter's tilt predictions
// drive the calm window: every seed plans a final approach and lands safely, no faster than
// allowed (the figures that compare the models are the simulator's campaigns).
TEST(CalmWindowClosedLoop, ResonatorTiltModelLandsOnTheBroadSea) {
  const LandingConfig resonator = config(TouchdownTiming::kCalmWindow);
  double tilt_r = 0;
  const int kSeeds = 6;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const Outcome a =
        fly(kMission, Vector3d(-6, 4, 0), broadSea(), Vector2d::Zero(), seed, resonator);
    ASSERT_TRUE(a.landed) << seed;
    EXPECT_GT(a.min_height_before_cut_m, 0.0) << seed;
    EXPECT_LT(std::abs(a.touchdown_rel_vz_mps), resonator.landing.max_touchdown_speed_mps) << seed;
    EXPECT_GE(countLog(a, "calm window: final approach for a touchdown"), 1) << seed;
    tilt_r += tiltAt(a) / kSeeds;
  }
  closedLoopLog("mean tilt: resonator %.2f deg\n", tilt_r * 180 / M_PI);
}
