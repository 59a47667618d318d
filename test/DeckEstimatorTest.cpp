// DeckEstimator: the deck height's low-pass, the pad's age and position uncertainty, the
// rangefinder's offset learned against vision from the range's deck datum, the datum of an
// estimate without it, the range hold (from the pad seen, from the predicted heave), the lift-off,
// the search centre.
#include <gtest/gtest.h>

#include <cmath>

#include "deckland/estimation/deck_estimator.h"

using deckland::DeckAxis;
using deckland::DeckEstimator;
using deckland::DeckEstimatorConfig;
using deckland::DeckState;
using deckland::PadObservation;
using deckland::RangeEstimate;
using deckland::VehicleState;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

constexpr double kDt = 0.02;

VehicleState vehicleAt(double t, const Vector3d& p, double vz = 0.0) {
  VehicleState v;
  v.stamp_s = t;
  v.position_w = p;
  v.velocity_w = Vector3d(0.0, 0.0, vz);
  return v;
}

PadObservation padAt(double t, const Vector3d& p) {
  PadObservation o;
  o.stamp_s = t;
  o.valid = true;
  o.position_w = p;
  o.position_std_m = 0.01;
  return o;
}

// A range estimate at the control time as GuidanceChain::rangeAt hands it in: the relative
// height and rate and the deck datum (the deck under the rangefinder in the world; NaN: none).
RangeEstimate rangeAt(double t, double h, double v = 0.0, double deck_z = std::nan(""),
                      double deck_vz = std::nan("")) {
  RangeEstimate r;
  r.stamp_s = t;
  r.valid = true;
  r.stale = false;
  r.height_m = h;
  r.velocity_mps = v;
  r.deck_height_w_m = deck_z;
  r.deck_velocity_w_mps = deck_vz;
  return r;
}

// The vehicle hovering at `z` over a pad at `deck_z`, with a range reading `offset` less than the
// true height (a rangefinder mounted that much below the vehicle's origin), for n steps from t.
double hover(DeckEstimator& e, double t, int n, double z, double deck_z, double offset) {
  for (int k = 0; k < n; ++k, t += kDt) {
    e.update(t, vehicleAt(t, Vector3d(0, 0, z)), padAt(t, Vector3d(0, 0, deck_z)),
             rangeAt(t, z - deck_z - offset, 0.0, deck_z + offset, 0.0));
  }
  return t;
}

}  // namespace

TEST(DeckEstimator, TheDeckHeightIsApproximateUntilSeenThenLowPassed) {
  DeckEstimatorConfig c;
  c.approx_deck_height_m = 0.7;
  c.deck_height_tau_s = 3.0;
  DeckEstimator e(c);
  e.reset(0.0);
  const VehicleState v = vehicleAt(0.0, Vector3d(0, 0, 4));
  EXPECT_DOUBLE_EQ(e.update(0.0, v, PadObservation{}, RangeEstimate{}).height_w_m, 0.7);
  EXPECT_FALSE(e.state().height_seen);
  // The first observation is taken as it is...
  EXPECT_DOUBLE_EQ(e.update(0.1, v, padAt(0.1, Vector3d(0, 0, 1.0)), RangeEstimate{}).height_w_m,
                   1.0);
  EXPECT_TRUE(e.state().height_seen);
  EXPECT_TRUE(e.state().new_pad);
  // ...the next ones low-passed with the time between their captures...
  const double a = 1.0 - std::exp(-0.5 / 3.0);
  EXPECT_DOUBLE_EQ(e.update(0.6, v, padAt(0.6, Vector3d(0, 0, 2.0)), RangeEstimate{}).height_w_m,
                   1.0 + a * 1.0);
  // ...and the same observation again is not new: the height stays.
  EXPECT_DOUBLE_EQ(e.update(0.62, v, padAt(0.6, Vector3d(0, 0, 5.0)), RangeEstimate{}).height_w_m,
                   1.0 + a * 1.0);
  EXPECT_FALSE(e.state().new_pad);
  // reset() forgets it.
  e.reset(1.0);
  EXPECT_DOUBLE_EQ(e.state().height_w_m, 0.7);
  EXPECT_FALSE(e.state().height_seen);
}

TEST(DeckEstimator, ThePadIsSeenThenRecentThenUnknownByItsAge) {
  DeckEstimatorConfig c;
  c.pad_timeout_s = 0.5;
  c.landing_pad_timeout_s = 2.5;
  DeckEstimator e(c);
  e.reset(0.0);
  PadObservation pad = padAt(1.0, Vector3d(1, 2, 0.5));
  pad.deck_roll_rad = 0.01;
  pad.deck_pitch_rad = -0.02;
  const VehicleState v = vehicleAt(1.0, Vector3d(0, 0, 3));
  DeckState s = e.update(1.2, v, pad, RangeEstimate{});
  EXPECT_TRUE(s.pad_seen);
  EXPECT_TRUE(s.pad_recent);
  EXPECT_NEAR(s.pad_age_s, 0.2, 1e-12);
  EXPECT_EQ(s.pad_xy_w, Vector2d(1, 2));
  EXPECT_DOUBLE_EQ(s.roll_rad, 0.01);
  EXPECT_DOUBLE_EQ(s.pitch_rad, -0.02);
  s = e.update(2.0, v, pad, RangeEstimate{});
  EXPECT_FALSE(s.pad_seen);
  EXPECT_TRUE(s.pad_recent);
  EXPECT_DOUBLE_EQ(s.roll_rad, 0.01);
  s = e.update(4.0, v, pad, RangeEstimate{});
  EXPECT_FALSE(s.pad_recent);
  EXPECT_TRUE(std::isnan(s.roll_rad));
  EXPECT_TRUE(std::isnan(s.pitch_rad));
  // A non-finite observation is never seen.
  pad.stamp_s = 4.0;
  pad.deck_roll_rad = std::nan("");
  EXPECT_FALSE(e.update(4.0, v, pad, RangeEstimate{}).pad_recent);
}

// pad_xy_std_m: the observation's 1-sigma without the pad's track; with it, the prediction's,
// which grows with the observation's age; unknown (NaN) once the pad is not recent.
TEST(DeckEstimator, ThePadPositionsUncertaintyGrowsWithItsAge) {
  for (const bool tracked : {false, true}) {
    SCOPED_TRACE(tracked ? "pad_motion" : "no pad_motion");
    DeckEstimatorConfig c;
    c.pad_motion.enabled = tracked;
    DeckEstimator e(c);
    e.reset(0.0);
    const VehicleState v = vehicleAt(1.0, Vector3d(0, 0, 3));
    double t = 1.0;
    for (; t < 2.0; t += kDt) e.update(t, v, padAt(t, Vector3d(1, 2, 0.5)), RangeEstimate{});
    const PadObservation last = padAt(t, Vector3d(1, 2, 0.5));
    const double seen = e.update(t, v, last, RangeEstimate{}).pad_xy_std_m;
    const double later = e.update(t + 1.0, v, last, RangeEstimate{}).pad_xy_std_m;
    if (tracked) {
      EXPECT_GE(seen, c.pad_motion.min_pad_std_m * 0.5);
      EXPECT_GT(later, 2.0 * seen);
    } else {
      EXPECT_DOUBLE_EQ(seen, last.position_std_m);
      EXPECT_DOUBLE_EQ(later, last.position_std_m);
    }
    EXPECT_TRUE(std::isnan(
        e.update(t + c.landing_pad_timeout_s + 0.1, v, last, RangeEstimate{}).pad_xy_std_m));
  }
}

TEST(DeckEstimator, LearnsTheRangefinderOffsetOverThePadOnly) {
  DeckEstimatorConfig c;
  DeckEstimator e(c);
  e.reset(0.0);
  // Off the pad (1 m away, over_pad_m 0.3): no pairs.
  double t = 0.0;
  for (int k = 0; k < 30; ++k, t += kDt) {
    e.update(t, vehicleAt(t, Vector3d(1, 0, 3)), padAt(t, Vector3d(0, 0, 0.5)),
             rangeAt(t, 2.4, 0.0, 0.6, 0.0));
  }
  EXPECT_FALSE(e.state().range_offset_learned);
  EXPECT_DOUBLE_EQ(e.state().range_offset_m, 0.0);
  // Over it: nine pairs are not enough, the tenth is. The range reads 0.1 m short:
  // offset = pad z - (vehicle z - range) = 0.5 - (3 - 2.4) = -0.1 m.
  t = hover(e, t, DeckEstimator::kMinOffsetPairs - 1, 3.0, 0.5, 0.1);
  EXPECT_FALSE(e.state().range_offset_learned);
  t = hover(e, t, 1, 3.0, 0.5, 0.1);
  EXPECT_TRUE(e.state().range_offset_learned);
  EXPECT_NEAR(e.state().range_offset_m, -0.1, 1e-12);
  EXPECT_TRUE(e.state().range_ok);
  EXPECT_NEAR(e.state().rel_height_m, 2.4, 1e-12);
}

TEST(DeckEstimator, TheRangeHoldReadsThePadSeenThroughTheLearnedOffset) {
  DeckEstimatorConfig c;
  c.range_timeout_s = 1.5;
  DeckEstimator e(c);
  e.reset(0.0);
  // Before the offset is learned, a lost range is not held.
  double t = hover(e, 0.0, 3, 3.0, 0.5, 0.1);
  DeckState s =
      e.update(t, vehicleAt(t, Vector3d(0, 0, 3)), padAt(t, Vector3d(0, 0, 0.5)), RangeEstimate{});
  EXPECT_FALSE(s.range_ok);
  EXPECT_FALSE(s.hold_ok);
  EXPECT_NE(s.hold_why_not.find("offset to the pad not yet learned"), std::string::npos);
  t = hover(e, t + kDt, 20, 3.0, 0.5, 0.1);
  // Learned, no heave model yet: the pad seen now, as the range would read it (0.1 m short).
  t += kDt;
  s = e.update(t, vehicleAt(t, Vector3d(0, 0, 2.0), -0.3), padAt(t, Vector3d(0, 0, 0.6)),
               RangeEstimate{});
  EXPECT_FALSE(s.range_ok);
  ASSERT_TRUE(s.hold_ok) << s.hold_why_not;
  EXPECT_NEAR(s.held_height_m, 2.0 - 0.6 - 0.1, 1e-9);
  EXPECT_NEAR(s.held_velocity_mps, -0.3, 1e-12);
  EXPECT_DOUBLE_EQ(s.held_deck_velocity_w_mps, 0.0);  // no model: the pad as seen
  // The measured values stay what the range said: guidance decides where it holds.
  EXPECT_DOUBLE_EQ(s.rel_height_m, 0.0);
  // Neither the pad nor a model: no hold.
  t += 1.0;
  s = e.update(t, vehicleAt(t, Vector3d(0, 0, 2.0)), PadObservation{}, RangeEstimate{});
  EXPECT_FALSE(s.hold_ok);
  EXPECT_EQ(s.hold_why_not, "(not held: neither a heave model nor the pad seen)");
  // Past range_timeout_s: none.
  t += 1.0;
  s = e.update(t, vehicleAt(t, Vector3d(0, 0, 2.0)), padAt(t, Vector3d(0, 0, 0.6)),
               RangeEstimate{});
  EXPECT_GT(s.range_lost_s, 1.5);
  EXPECT_FALSE(s.hold_ok);
  EXPECT_EQ(s.hold_why_not, "for over 1.5 s");
  // range_timeout_s 0: never held, no reason.
  DeckEstimatorConfig off = c;
  off.range_timeout_s = 0.0;
  DeckEstimator f(off);
  f.reset(0.0);
  t = hover(f, 0.0, 20, 3.0, 0.5, 0.1);
  s = f.update(t, vehicleAt(t, Vector3d(0, 0, 3)), padAt(t, Vector3d(0, 0, 0.5)), RangeEstimate{});
  EXPECT_FALSE(s.hold_ok);
  EXPECT_TRUE(s.hold_why_not.empty());
}

TEST(DeckEstimator, TheRangeHoldReadsThePredictedHeaveWhenConfident) {
  DeckEstimator e{DeckEstimatorConfig{}};
  e.reset(0.0);
  // A deck heaving 0.25 m at 0.8 rad/s, the vehicle hovering over it at 3 m, the range 0.1 m short
  // and the pad seen at each step, for 80 s: the heave is learned from the range.
  auto deck = [](double t) { return 0.5 + 0.25 * std::sin(0.8 * t); };
  auto deck_vz = [](double t) { return 0.2 * std::cos(0.8 * t); };
  double t = 0.0;
  for (; t < 80.0; t += kDt) {
    e.update(t, vehicleAt(t, Vector3d(0, 0, 3)), padAt(t, Vector3d(0, 0, deck(t))),
             rangeAt(t, 3.0 - deck(t) - 0.1, -deck_vz(t), deck(t) + 0.1, deck_vz(t)));
  }
  ASSERT_TRUE(e.state().range_offset_learned);
  EXPECT_NEAR(e.state().range_offset_m, -0.1, 0.01);
  ASSERT_TRUE(e.predictor().confident(DeckAxis::kHeave, 0.5));
  EXPECT_NEAR(e.state().velocity_w_mps, deck_vz(t - kDt), 0.02);
  // The range and the pad lost: the hold is the predicted deck, as the range would read it.
  const DeckState& s =
      e.update(t, vehicleAt(t, Vector3d(0, 0, 2.0), -0.1), PadObservation{}, RangeEstimate{});
  ASSERT_TRUE(s.hold_ok) << s.hold_why_not;
  const deckland::DeckPrediction d = s.predict(DeckAxis::kHeave, t);
  EXPECT_NEAR(s.held_height_m, 2.0 - (d.value - s.range_offset_m), 1e-9);
  EXPECT_NEAR(s.held_height_m, 2.0 - deck(t) - 0.1, 0.02);
  EXPECT_NEAR(s.held_velocity_mps, -0.1 - deck_vz(t), 0.02);
  EXPECT_NEAR(s.held_deck_velocity_w_mps, deck_vz(t), 0.02);
}

TEST(DeckEstimator, LiftOffIsTheRangeLeavingTheDeck) {
  DeckEstimatorConfig c;
  c.lift_off_height_m = 0.25;
  DeckEstimator e(c);
  e.reset(0.0);
  const VehicleState v = vehicleAt(0.0, Vector3d(0, 0, 1));
  e.update(1.0, v, PadObservation{}, rangeAt(1.0, 0.5));
  EXPECT_LT(e.state().lift_off_s, -1e299);  // never on the deck
  e.update(2.0, v, PadObservation{}, rangeAt(2.0, 0.1));
  e.update(2.5, v, PadObservation{}, RangeEstimate{});  // unusable: no change
  EXPECT_LT(e.state().lift_off_s, -1e299);
  e.update(3.0, v, PadObservation{}, rangeAt(3.0, 0.3));
  EXPECT_DOUBLE_EQ(e.state().lift_off_s, 3.0);
  e.update(4.0, v, PadObservation{}, rangeAt(4.0, 0.4));
  EXPECT_DOUBLE_EQ(e.state().lift_off_s, 3.0);
  // A stale estimate is not usable.
  RangeEstimate old = rangeAt(4.0, 0.1);
  EXPECT_FALSE(e.update(5.0, v, PadObservation{}, old).range_ok);
  EXPECT_DOUBLE_EQ(e.state().range_lost_s, 1.0);
}

TEST(DeckEstimator, TheHeaveAndTheOffsetReadTheRangesDeckDatumNotTheVehicleMinusTheRange) {
  DeckEstimator e{DeckEstimatorConfig{}};
  e.reset(0.0);
  // The estimate brought to the control time while the step's vehicle state is an older one
  // (3.0 m, where the vehicle was; at the control time it is 3.02 m): the deck datum says the
  // deck is at 0.62 m, the vehicle's height minus the range would say 0.60 m.
  double t = 0.0;
  for (int k = 0; k < DeckEstimator::kMinOffsetPairs + 5; ++k, t += kDt) {
    const DeckState& s = e.update(t, vehicleAt(t, Vector3d(0, 0, 3)), padAt(t, Vector3d(0, 0, 0.5)),
                                  rangeAt(t, 2.4, -0.1, 0.62, 0.05));
    EXPECT_DOUBLE_EQ(s.range_deck_height_w_m, 0.62);
    EXPECT_DOUBLE_EQ(s.range_deck_velocity_w_mps, 0.05);
    EXPECT_DOUBLE_EQ(s.rel_height_m, 2.4);  // guidance's relative height, as handed in
  }
  ASSERT_TRUE(e.state().range_offset_learned);
  EXPECT_NEAR(e.state().range_offset_m, 0.5 - 0.62, 1e-12);
}

TEST(DeckEstimator, AnEstimateWithoutItsDeckDatumGetsItByEq2WithTheVehicleOfItsTimes) {
  DeckEstimator e{DeckEstimatorConfig{}};
  e.reset(0.0);
  // The vehicle descending, vz(t) = -t: at 0.2 s it is at 2.0 - 0.02 m and sinks at 0.2 m/s.
  double t = 0.0;
  for (; t < 0.5; t += kDt) {
    e.update(t, vehicleAt(t, Vector3d(0, 0, 2.0 - 0.5 * t * t), -1.0 * t), PadObservation{},
             RangeEstimate{});
  }
  // The paper's filter: predicted to 0.4 s, its velocity that of its last reading at 0.2 s,
  // closing at 0.5 m/s then: the deck rises at -0.2 + 0.5 = 0.3 m/s.
  RangeEstimate r = rangeAt(0.4, 1.5, -0.5);
  r.velocity_stamp_s = 0.2;
  const DeckState& s =
      e.update(t, vehicleAt(t, Vector3d(0, 0, 2.0 - 0.5 * t * t), -t), PadObservation{}, r);
  EXPECT_NEAR(s.range_deck_velocity_w_mps, 0.3, 1e-9);
  EXPECT_NEAR(s.range_deck_height_w_m, (2.0 - 0.5 * 0.4 * 0.4) - 1.5, 1e-4);
  EXPECT_DOUBLE_EQ(s.rel_height_m, 1.5);  // guidance's relative height, as handed in
}

TEST(DeckEstimator, TheSearchCentreIsTheApproximatePadWithoutATrack) {
  DeckEstimatorConfig c;
  DeckEstimator e(c);
  e.reset(0.0);
  EXPECT_FALSE(e.searchCentre(0.0).has_value());
  e.setApproximatePad(0.0, Vector2d(3, 4), true);
  Vector2d v(9, 9);
  const auto centre = e.searchCentre(1.0, &v);
  ASSERT_TRUE(centre.has_value());
  EXPECT_EQ(*centre, Vector2d(3, 4));
  EXPECT_EQ(v, Vector2d::Zero());
  EXPECT_FALSE(e.trackedPad(1.0).has_value());  // pad_motion off
  // Not finite: ignored. reset() keeps it.
  e.setApproximatePad(1.0, Vector2d(std::nan(""), 0), true);
  e.reset(2.0);
  EXPECT_EQ(*e.approximatePad(), Vector2d(3, 4));
}
