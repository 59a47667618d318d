// Latency compensation (latency.h): delayed ranges brought forward with the vehicle's own motion,
// out-of-order readings re-ordered, NaN and stale refused, the state history, the config section.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <random>
#include <utility>

#include "deckland/guidance/params.h"
#include "deckland/input_error.h"
#include "deckland/estimation/latency.h"

using deckland::CompensatedRangeFilter;
using deckland::LatencyConfig;

namespace {
LatencyConfig compensated() {
  LatencyConfig c;
  c.compensation = true;
  return c;
}
}  // namespace
using deckland::RangeEstimate;
using deckland::RangeFilterConfig;
using deckland::RangeReject;
using deckland::StateHistory;
using deckland::VehicleState;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The vehicle brakes and accelerates over the deck (what the final descent's commands do), the
// deck heaves: z_v(t) = 2 - 0.3 t + 0.25 sin(2.5 t), z_d(t) = 0.2 sin(0.9 t).
double vehicleZ(double t) { return 2.0 - 0.3 * t + 0.25 * std::sin(2.5 * t); }
double vehicleVz(double t) { return -0.3 + 0.625 * std::cos(2.5 * t); }
double deckZ(double t) { return 0.2 * std::sin(0.9 * t); }
double deckVz(double t) { return 0.18 * std::cos(0.9 * t); }

VehicleState stateAt(double t) {
  VehicleState s;
  s.stamp_s = t;
  s.position_w = Eigen::Vector3d(0.0, 0.0, vehicleZ(t));
  s.velocity_w = Eigen::Vector3d(0.0, 0.0, vehicleVz(t));
  return s;
}

// The address of a looked-up state, for the duration of the full expression (null when none).
const VehicleState* ptr(const std::optional<VehicleState>& s) { return s ? &*s : nullptr; }

struct Errors {
  double height_rms = 0, velocity_rms = 0;
};

// Readings of the truth (plus seeded noise) at 30 Hz, delivered latency_s after capture; vehicle
// states at 100 Hz without delay; the estimate at each 100 Hz control step compared with the
// truth at that step, after 1 s.
Errors fly(bool compensation, double latency_s, unsigned seed) {
  LatencyConfig lc;
  lc.compensation = compensation;
  CompensatedRangeFilter f(RangeFilterConfig{}, lc);
  StateHistory history(2.0);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::deque<std::pair<double, double>> in_flight;  // (capture stamp, range)
  int next_reading = 0;
  Errors e;
  int n = 0;
  for (int k = 0; k <= 400; ++k) {
    const double now = k * 0.01;
    history.add(stateAt(now));
    while (next_reading / 30.0 <= now + 1e-9) {
      const double tc = next_reading / 30.0;
      in_flight.emplace_back(tc, vehicleZ(tc) - deckZ(tc) + noise(rng));
      ++next_reading;
    }
    while (!in_flight.empty() && in_flight.front().first + latency_s <= now + 1e-9) {
      const auto s = history.at(in_flight.front().first);
      f.update(in_flight.front().first, in_flight.front().second, s ? &*s : nullptr);
      in_flight.pop_front();
    }
    if (now < 1.0) continue;
    const RangeEstimate est = f.estimate(now, history);
    EXPECT_TRUE(est.valid) << "t=" << now;
    EXPECT_DOUBLE_EQ(est.stamp_s, now);
    const double eh = est.height_m - (vehicleZ(now) - deckZ(now));
    const double ev = est.velocity_mps - (vehicleVz(now) - deckVz(now));
    e.height_rms += eh * eh;
    e.velocity_rms += ev * ev;
    ++n;
  }
  e.height_rms = std::sqrt(e.height_rms / n);
  e.velocity_rms = std::sqrt(e.velocity_rms / n);
  return e;
}

}  // namespace

TEST(LatencyCompensation, DelayedRangeMatchesTheTruthAtTheControlTime) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Errors on = fly(true, 0.15, seed);
    const Errors off = fly(false, 0.15, seed);
    // Compensated: only the deck's motion over 0.15 s is predicted (its acceleration is at most
    // 0.16 m/s^2): centimetre-level. Uncompensated: the vehicle's own braking is missed.
    EXPECT_LT(on.height_rms, 0.02) << "seed " << seed;
    EXPECT_LT(on.velocity_rms, 0.12) << "seed " << seed;
    EXPECT_GT(off.height_rms, 2.0 * on.height_rms) << "seed " << seed;
    EXPECT_GT(off.velocity_rms, 1.5 * on.velocity_rms) << "seed " << seed;
  }
}

TEST(LatencyCompensation, WithoutLatencyBothChainsAgreeClosely) {
  const Errors on = fly(true, 0.0, 4);
  const Errors off = fly(false, 0.0, 4);
  EXPECT_LT(on.height_rms, 0.02);
  EXPECT_LT(off.height_rms, 0.03);
  EXPECT_LT(std::abs(on.height_rms - off.height_rms), 0.02);
}

TEST(LatencyCompensation, BringForwardFollowsTheEquations) {
  RangeEstimate at_capture;
  at_capture.stamp_s = 10.0;
  at_capture.valid = true;
  at_capture.stale = false;
  at_capture.height_m = 1.0;
  at_capture.velocity_mps = -0.5;
  at_capture.height_var_m2 = 1e-4;
  at_capture.velocity_var_m2ps2 = 0.01;
  VehicleState then;
  then.stamp_s = 10.0;
  then.position_w.z() = 3.0;
  then.velocity_w.z() = -0.4;  // deck: z 2.0, vz +0.1
  VehicleState now = then;
  now.stamp_s = 10.2;
  now.position_w.z() = 2.95;
  now.velocity_w.z() = 0.0;  // the vehicle braked
  const RangeEstimate e = deckland::bringForward(at_capture, then, now, 10.2, 0.5);
  EXPECT_NEAR(e.height_m, 2.95 - (2.0 + 0.1 * 0.2), 1e-12);
  EXPECT_NEAR(e.velocity_mps, 0.0 - 0.1, 1e-12);
  EXPECT_NEAR(e.height_var_m2, 1e-4 + 0.04 * 0.01, 1e-15);
  // Its deck datum: derived at the capture (none was given), carried forward at its rate.
  EXPECT_NEAR(e.deck_height_w_m, 2.0 + 0.1 * 0.2, 1e-12);
  EXPECT_NEAR(e.deck_velocity_w_mps, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(e.stamp_s, 10.2);
  EXPECT_DOUBLE_EQ(e.velocity_stamp_s, 10.2);  // the vehicle's velocity now is in it
  EXPECT_TRUE(e.valid);
  // A deck datum given with the estimate (the compensated filter's own) is the one carried
  // forward: the vehicle's state at the capture is not used for it.
  RangeEstimate with_datum = at_capture;
  with_datum.deck_height_w_m = 2.05;
  with_datum.deck_velocity_w_mps = 0.2;
  const RangeEstimate d = deckland::bringForward(with_datum, then, now, 10.2, 0.5);
  EXPECT_NEAR(d.deck_height_w_m, 2.05 + 0.2 * 0.2, 1e-12);
  EXPECT_NEAR(d.height_m, 2.95 - (2.05 + 0.2 * 0.2), 1e-12);
  EXPECT_NEAR(d.velocity_mps, 0.0 - 0.2, 1e-12);
  // Beyond max_forward_s, backwards in time, or with a NaN state: unchanged, its stamp too.
  EXPECT_DOUBLE_EQ(deckland::bringForward(at_capture, then, now, 10.2, 0.1).stamp_s, 10.0);
  EXPECT_DOUBLE_EQ(deckland::bringForward(at_capture, then, now, 9.9, 0.5).height_m, 1.0);
  VehicleState bad = now;
  bad.position_w.z() = kNaN;
  EXPECT_DOUBLE_EQ(deckland::bringForward(at_capture, then, bad, 10.2, 0.5).height_m, 1.0);
  // An invalid estimate stays invalid.
  RangeEstimate stale = at_capture;
  stale.valid = false;
  stale.stale = true;
  const RangeEstimate s = deckland::bringForward(stale, then, now, 10.2, 0.5);
  EXPECT_FALSE(s.valid);
  EXPECT_TRUE(s.stale);
}

TEST(LatencyCompensation, RelayedThroughBringForwardEqualsTheDirectEstimate) {
  // The ROS split: range_filter publishes the estimate at the capture time, landing brings it
  // forward with its own state history. Same figures as the estimate at the control time.
  CompensatedRangeFilter f(RangeFilterConfig{}, compensated());
  StateHistory history;
  for (int k = 0; k <= 200; ++k) history.add(stateAt(k * 0.01));
  for (int k = 0; k < 45; ++k) {
    const double t = k / 30.0;
    const auto s = history.at(t);
    ASSERT_EQ(f.update(t, vehicleZ(t) - deckZ(t), &*s), RangeReject::kNone);
  }
  const double tc = 44 / 30.0, now = tc + 0.15;
  const RangeEstimate direct = f.estimate(now, history);
  const RangeEstimate relayed =
      deckland::bringForward(f.estimate(tc, history), *history.at(tc), *history.at(now), now, 0.5);
  EXPECT_NEAR(relayed.height_m, direct.height_m, 1e-9);
  EXPECT_NEAR(relayed.velocity_mps, direct.velocity_mps, 1e-9);
  EXPECT_DOUBLE_EQ(direct.velocity_stamp_s, now);
  EXPECT_DOUBLE_EQ(relayed.velocity_stamp_s, now);
  // The height at the last reading is a relative height too (the motor cut reads it): the
  // vehicle's height at that reading minus the deck's, not the filter's world state.
  EXPECT_NEAR(direct.reading_height_m, vehicleZ(tc) - deckZ(tc), 0.01);
  EXPECT_NEAR(direct.height_m, vehicleZ(now) - deckZ(now), 0.01);
  // The deck datum is the filter's own state, in the world, relayed or not.
  EXPECT_NEAR(direct.deck_height_w_m, deckZ(now), 0.01);
  EXPECT_NEAR(relayed.deck_height_w_m, direct.deck_height_w_m, 1e-9);
  EXPECT_NEAR(relayed.deck_velocity_w_mps, direct.deck_velocity_w_mps, 1e-9);
  EXPECT_NEAR(direct.height_m, history.at(now)->position_w.z() - direct.deck_height_w_m, 1e-12);
}

TEST(LatencyCompensation, OutOfOrderReadingsAreReplayedInStampOrder) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<std::pair<double, double>> readings;
  for (int k = 0; k < 60; ++k) {
    const double t = k / 30.0;
    readings.emplace_back(t, 1.5 - 0.2 * t + noise(rng));
  }
  // With compensation each reading carries the vehicle's state at its capture.
  StateHistory history;
  for (int k = 0; k <= 300; ++k) history.add(stateAt(k * 0.01));
  auto feed = [&](CompensatedRangeFilter& f, std::size_t i) {
    const auto s = history.at(readings[i].first);
    return f.update(readings[i].first, readings[i].second, &*s);
  };
  CompensatedRangeFilter in_order(RangeFilterConfig{}, compensated());
  for (std::size_t i = 0; i < readings.size(); ++i)
    ASSERT_EQ(feed(in_order, i), RangeReject::kNone);
  // The same readings with pairs swapped (each within the re-order window).
  CompensatedRangeFilter swapped(RangeFilterConfig{}, compensated());
  for (std::size_t i = 0; i + 1 < readings.size(); i += 2) {
    if (i % 10 == 4) {
      EXPECT_EQ(feed(swapped, i + 1), RangeReject::kNone);
      EXPECT_EQ(feed(swapped, i), RangeReject::kNone);
    } else {
      feed(swapped, i);
      feed(swapped, i + 1);
    }
  }
  EXPECT_EQ(swapped.counters().reordered, 6u);
  EXPECT_EQ(swapped.counters().too_late, 0u);
  EXPECT_NEAR(swapped.filter().state()(0), in_order.filter().state()(0), 1e-12);
  EXPECT_NEAR(swapped.filter().state()(1), in_order.filter().state()(1), 1e-12);
  EXPECT_EQ(swapped.filter().counters().accepted, in_order.filter().counters().accepted);
  EXPECT_EQ(swapped.filter().counters().out_of_order, 0u);
}

TEST(LatencyCompensation, ReadingsOlderThanTheWindowAreRefusedAndCounted) {
  // Without compensation (the paper's chain) the re-ordering works alike, with no state needed.
  LatencyConfig lc;
  lc.compensation = false;
  lc.reorder_window_s = 0.1;
  CompensatedRangeFilter f(RangeFilterConfig{}, lc);
  for (int k = 0; k < 30; ++k) f.update(k / 30.0, 1.0, nullptr);
  const Eigen::Vector2d before = f.filter().state();
  EXPECT_EQ(f.update(20 / 30.0 + 0.001, 1.0, nullptr), RangeReject::kOutOfOrder);  // 0.3 s late
  EXPECT_EQ(f.update(29 / 30.0, 1.0, nullptr), RangeReject::kOutOfOrder);  // a duplicate stamp
  EXPECT_EQ(f.update(kNaN, 1.0, nullptr), RangeReject::kOutOfOrder);
  EXPECT_EQ(f.counters().too_late, 2u);
  EXPECT_EQ(f.filter().counters().out_of_order, 3u);
  EXPECT_EQ(f.filter().state(), before);
  EXPECT_EQ(f.update(28.5 / 30.0, 1.0, nullptr), RangeReject::kNone);  // inside the window
  EXPECT_EQ(f.counters().reordered, 1u);
  // Window 0: every out-of-order reading is refused.
  lc.reorder_window_s = 0.0;
  CompensatedRangeFilter strict(RangeFilterConfig{}, lc);
  strict.update(0.0, 1.0, nullptr);
  strict.update(0.1, 1.0, nullptr);
  EXPECT_EQ(strict.update(0.05, 1.0, nullptr), RangeReject::kOutOfOrder);
  EXPECT_EQ(strict.counters().reordered, 0u);
  EXPECT_EQ(strict.counters().too_late, 1u);
}

TEST(LatencyCompensation, NaNAndStaleNeverReachTheEstimate) {
  CompensatedRangeFilter f(RangeFilterConfig{}, compensated());
  StateHistory history;
  for (int k = 0; k <= 100; ++k) history.add(stateAt(k * 0.01));
  EXPECT_FALSE(f.estimate(0.5, history).valid);  // no reading yet
  for (int k = 0; k < 10; ++k) {
    const double t = k / 30.0;
    EXPECT_EQ(f.update(t, vehicleZ(t) - deckZ(t), ptr(history.at(t))), RangeReject::kNone);
  }
  EXPECT_EQ(f.update(0.34, kNaN, ptr(history.at(0.34))), RangeReject::kNotFinite);
  EXPECT_EQ(f.update(0.35, std::numeric_limits<double>::infinity(), ptr(history.at(0.35))),
            RangeReject::kNotFinite);
  // Compensation needs the vehicle's state at the capture: without it the reading is refused.
  EXPECT_EQ(f.update(0.36, 1.0, nullptr), RangeReject::kNoState);
  EXPECT_EQ(f.counters().no_state, 1u);
  VehicleState nan_state = *history.at(0.37);
  nan_state.position_w.z() = kNaN;
  EXPECT_EQ(f.update(0.37, 1.0, &nan_state), RangeReject::kNotFinite);
  const RangeEstimate fresh = f.estimate(0.4, history);
  EXPECT_TRUE(fresh.valid);
  EXPECT_TRUE(std::isfinite(fresh.height_m));
  EXPECT_NEAR(fresh.height_m, vehicleZ(0.4) - deckZ(0.4), 0.03);
  // Last accepted reading at 0.3 s, stale_timeout_s 0.3: stale at 0.7 s, compensated or not.
  const RangeEstimate old = f.estimate(0.7, history);
  EXPECT_TRUE(old.stale);
  EXPECT_FALSE(old.valid);
  EXPECT_FALSE(f.estimate(kNaN, history).valid);
  // Compensation without the vehicle's state at the control time: not valid.
  const StateHistory none;
  EXPECT_FALSE(f.estimate(0.4, none).valid);
}

TEST(StateHistory, InterpolatesAndRefusesBadStates) {
  StateHistory h(1.0);
  EXPECT_FALSE(h.at(0.0).has_value());
  EXPECT_TRUE(h.add(stateAt(0.0)));
  EXPECT_TRUE(h.add(stateAt(0.1)));
  VehicleState nan = stateAt(0.2);
  nan.velocity_w.x() = kNaN;
  EXPECT_FALSE(h.add(nan));
  EXPECT_FALSE(h.add(stateAt(0.05)));  // backwards
  const auto mid = h.at(0.04);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->position_w.z(), 0.6 * vehicleZ(0.0) + 0.4 * vehicleZ(0.1), 1e-12);
  EXPECT_DOUBLE_EQ(mid->stamp_s, 0.04);
  const auto after = h.at(0.5);  // extrapolated 0.1 s at most
  ASSERT_TRUE(after.has_value());
  EXPECT_NEAR(after->position_w.z(), vehicleZ(0.1) + 0.1 * vehicleVz(0.1), 1e-12);
  for (int k = 2; k <= 30; ++k) h.add(stateAt(k * 0.1));
  EXPECT_GE(h.oldest().stamp_s, 2.0 - 1e-9);
  EXPECT_DOUBLE_EQ(h.newest().stamp_s, 3.0);
}

TEST(LatencyConfig, ReadFromLandingYamlAndChecked) {
  const auto c = deckland::parseLandingConfig(
      "latency:\n  compensation: false\n  reorder_window_s: 0.2\n  max_forward_s: 0.4\n");
  EXPECT_FALSE(c.latency.compensation);
  EXPECT_DOUBLE_EQ(c.latency.reorder_window_s, 0.2);
  EXPECT_DOUBLE_EQ(c.latency.max_forward_s, 0.4);
  // The default, as measured in docs/results.md (latency).
  EXPECT_TRUE(deckland::LandingConfig{}.latency.compensation);
  try {
    deckland::parseLandingConfig("latency:\n  reorder_window_s: 3.0\n", "landing.yaml");
    ADD_FAILURE() << "a window of 3 s was accepted";
  } catch (const deckland::InputError& e) {
    EXPECT_EQ(e.field(), "latency.reorder_window_s");
    EXPECT_EQ(e.line(), 2);
  }
  EXPECT_THROW(deckland::parseLandingConfig("latency:\n  compensate: true\n"),
               deckland::InputError);
  EXPECT_THROW(deckland::parseLandingConfig("latency:\n  max_forward_s: 0\n"),
               deckland::InputError);
  LatencyConfig bad;
  bad.max_forward_s = kNaN;
  EXPECT_THROW(CompensatedRangeFilter(RangeFilterConfig{}, bad), deckland::InputError);
}

// The state-estimate smoother (StateSmoother, landing.state_estimate).
namespace {
VehicleState stateAt(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  VehicleState s;
  s.stamp_s = t;
  s.position_w = p;
  s.velocity_w = v;
  return s;
}
}  // namespace

TEST(StateSmoother, AveragesWhitePositionNoiseAndFollowsTheMotionWithoutLag) {
  deckland::StateSmoother smoother;  // tau 0.5 s
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);  // a GPS fix's scatter, 5 cm
  const Eigen::Vector3d v(1.0, -0.5, 0.2);            // constant motion, m/s
  double raw2 = 0, smooth2 = 0, smooth_mean = 0;
  int n = 0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.02 * k;
    const Eigen::Vector3d truth = v * t;
    const Eigen::Vector3d raw = truth + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const VehicleState out = smoother.smooth(stateAt(t, raw, v));
    EXPECT_DOUBLE_EQ(out.velocity_w.x(), v.x());  // passed on
    if (k >= 100) {                               // after 4 tau
      raw2 += (raw - truth).squaredNorm();
      smooth2 += (out.position_w - truth).squaredNorm();
      smooth_mean += (out.position_w - truth).x();
      ++n;
    }
  }
  const double raw_rms = std::sqrt(raw2 / n), smooth_rms = std::sqrt(smooth2 / n);
  EXPECT_NEAR(raw_rms, 0.05 * std::sqrt(3.0), 0.01);
  // About sqrt(dt / (2 tau)) of the noise: 0.14; well under a third.
  EXPECT_LT(smooth_rms, raw_rms / 3.0);
  // No lag behind the motion: the mean error stays at the noise's own scale, not v * tau (0.5 m).
  EXPECT_LT(std::abs(smooth_mean / n), 0.01);
}

TEST(StateSmoother, FollowsASlowBiasAndRestartsAfterAGap) {
  deckland::StateSmoother smoother;
  // The estimate says the vehicle is still, while its position creeps (a GPS bias, 2 cm/s):
  // the smoothed position follows within a couple of centimetres. (A real estimate of a still
  // vehicle is near zero, not exactly zero in all axes: that is a missing velocity, tested below.)
  const Eigen::Vector3d still(0.0, 0.0, 1e-4);
  VehicleState out;
  for (int k = 0; k <= 500; ++k) {
    const double t = 0.02 * k;
    out = smoother.smooth(stateAt(t, Eigen::Vector3d(0.02 * t, 0.0, 0.0), still));
  }
  EXPECT_NEAR(out.position_w.x(), 0.2, 0.02);
  // A gap beyond max_gap_s (0.5 s): restarts at the estimate.
  out = smoother.smooth(stateAt(12.0, Eigen::Vector3d(5.0, 0.0, 0.0), still));
  EXPECT_DOUBLE_EQ(out.position_w.x(), 5.0);
  // A stamp going backwards: restarts too (the pipeline refuses it before the smoother).
  out = smoother.smooth(stateAt(11.0, Eigen::Vector3d(-1.0, 0.0, 0.0), still));
  EXPECT_DOUBLE_EQ(out.position_w.x(), -1.0);
  // NaN goes through unchanged and does not enter the filter.
  out = smoother.smooth(stateAt(11.02, Eigen::Vector3d(kNaN, 0.0, 0.0), still));
  EXPECT_TRUE(std::isnan(out.position_w.x()));
  out = smoother.smooth(stateAt(11.04, Eigen::Vector3d(-1.0, 0.0, 0.0), still));
  EXPECT_NEAR(out.position_w.x(), -1.0, 1e-12);
  // reset() (the estimator itself was reset, its position jumped): the next estimate is taken
  // whole, not pulled towards over tau.
  out = smoother.smooth(stateAt(11.06, Eigen::Vector3d(-1.0, 0.0, 0.0), still));
  const VehicleState pulled = deckland::StateSmoother(smoother).smooth(
      stateAt(11.08, Eigen::Vector3d(2.0, 0.0, 0.0), still));
  EXPECT_LT(pulled.position_w.x(), 0.0);  // without the reset: pulled only a little towards 2 m
  smoother.reset();
  out = smoother.smooth(stateAt(11.08, Eigen::Vector3d(2.0, 0.0, 0.0), still));
  EXPECT_DOUBLE_EQ(out.position_w.x(), 2.0);
}

TEST(StateSmoother, AnEstimateWithoutItsVelocityIsPassedOnUnsmoothed) {
  // An odometry whose twist is not filled: the vehicle flies at 2 m/s, its velocity reads exactly
  // zero. Smoothed with that velocity the position would lag by about speed x tau (1 m).
  deckland::StateSmoother smoother;  // tau 0.5 s
  const Eigen::Vector3d v(2.0, 0.0, 0.0);
  bool told = false;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.02 * k;
    const VehicleState in = stateAt(t, v * t, Eigen::Vector3d::Zero());
    const VehicleState out = smoother.smooth(in);
    if (v.x() * t > deckland::MissingVelocityCheck::kMove_m + 0.05) {
      EXPECT_TRUE(smoother.velocityMissing()) << "at t " << t;
      EXPECT_DOUBLE_EQ(out.position_w.x(), in.position_w.x()) << "at t " << t;  // as it comes
    } else if (v.x() * t < deckland::MissingVelocityCheck::kMove_m) {
      EXPECT_FALSE(smoother.velocityMissing()) << "at t " << t;
    }
    told = told || smoother.velocityMissing();
  }
  EXPECT_TRUE(told);
  // The same estimates with their velocity: smoothed again, from the estimate (no jump back).
  VehicleState out = smoother.smooth(stateAt(2.02, v * 2.02, v));
  EXPECT_FALSE(smoother.velocityMissing());
  EXPECT_DOUBLE_EQ(out.position_w.x(), v.x() * 2.02);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  double err2 = 0, raw2 = 0;
  for (int k = 102; k <= 400; ++k) {
    const double t = 0.02 * k;
    const double n = noise(rng);
    out = smoother.smooth(stateAt(t, v * t + Eigen::Vector3d(n, 0, 0), v));
    if (k > 200) {
      err2 += std::pow(out.position_w.x() - v.x() * t, 2);
      raw2 += n * n;
    }
  }
  EXPECT_LT(err2, raw2 / 9.0);  // the noise is averaged again
  // A vehicle at rest reading exactly zero is not flagged, and reset() clears the flag.
  deckland::StateSmoother at_rest;
  for (int k = 0; k <= 100; ++k) {
    at_rest.smooth(stateAt(0.02 * k, Eigen::Vector3d(1.0, 2.0, 0.1), Eigen::Vector3d::Zero()));
  }
  EXPECT_FALSE(at_rest.velocityMissing());
  deckland::StateSmoother flagged;
  flagged.smooth(stateAt(0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
  flagged.smooth(stateAt(0.02, Eigen::Vector3d(0.3, 0.0, 0.0), Eigen::Vector3d::Zero()));
  ASSERT_TRUE(flagged.velocityMissing());
  flagged.reset();
  EXPECT_FALSE(flagged.velocityMissing());
}

TEST(StateSmoother, OffPassesTheEstimateThroughAndTheConfigIsChecked) {
  deckland::StateSmootherConfig off;
  off.position_tau_s = 0.0;
  deckland::StateSmoother smoother(off);
  smoother.smooth(stateAt(0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
  const VehicleState out =
      smoother.smooth(stateAt(0.02, Eigen::Vector3d(0.3, 0.0, 0.0), Eigen::Vector3d::Zero()));
  EXPECT_DOUBLE_EQ(out.position_w.x(), 0.3);
  const auto c = deckland::parseLandingConfig("state_estimate:\n  position_tau_s: 1.5\n");
  EXPECT_DOUBLE_EQ(c.state_estimate.position_tau_s, 1.5);
  try {
    deckland::parseLandingConfig("state_estimate:\n  position_tau_s: 9\n", "landing.yaml");
    ADD_FAILURE() << "a time constant of 9 s was accepted";
  } catch (const deckland::InputError& e) {
    EXPECT_EQ(e.field(), "state_estimate.position_tau_s");
    EXPECT_EQ(e.line(), 2);
  }
  EXPECT_THROW(deckland::parseLandingConfig("state_estimate:\n  tau: 1\n"), deckland::InputError);
  deckland::StateSmootherConfig bad;
  bad.max_gap_s = kNaN;
  EXPECT_THROW(deckland::StateSmoother{bad}, deckland::InputError);
}
