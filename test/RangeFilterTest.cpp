// The range filter: eq. (2) plus what the HC-SR04 needs (gating, dropouts, staleness, restarts).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "deckland/input_error.h"
#include "deckland/estimation/range_filter.h"

using deckland::RangeEstimate;
using deckland::RangeFilter;
using deckland::RangeFilterConfig;
using deckland::RangeReject;

namespace {

constexpr double kRateHz = 30.0;
constexpr double kNoiseM = 0.01;

struct Errors {
  double height_rms = 0, height_max = 0, velocity_rms = 0, velocity_max = 0;
};

// Feed truth h(t) + noise at 30 Hz for duration_s, measure errors after settle_s.
Errors run(const std::function<double(double)>& h, const std::function<double(double)>& v,
           double duration_s, unsigned seed, RangeFilter& f, double settle_s = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, kNoiseM);
  Errors e;
  int n = 0;
  for (int k = 0; k * (1.0 / kRateHz) <= duration_s; ++k) {
    const double t = k / kRateHz;
    f.update(t, h(t) + noise(rng));
    const RangeEstimate est = f.estimate(t);
    if (t < settle_s) continue;
    EXPECT_TRUE(est.valid) << "t=" << t;
    const double eh = est.height_m - h(t), ev = est.velocity_mps - v(t);
    e.height_rms += eh * eh;
    e.velocity_rms += ev * ev;
    e.height_max = std::max(e.height_max, std::abs(eh));
    e.velocity_max = std::max(e.velocity_max, std::abs(ev));
    ++n;
  }
  e.height_rms = std::sqrt(e.height_rms / n);
  e.velocity_rms = std::sqrt(e.velocity_rms / n);
  return e;
}

}  // namespace

class RangeFilterRamp : public ::testing::TestWithParam<std::tuple<unsigned, double>> {};

TEST_P(RangeFilterRamp, ConvergesOnNoisyRamp) {
  const auto [seed, rate_mps] = GetParam();
  RangeFilter f{RangeFilterConfig{}};
  const auto h = [r = rate_mps](double t) { return 3.5 + r * t; };
  const auto v = [r = rate_mps](double) { return r; };
  const Errors e = run(h, v, 8.0, seed, f);
  // Better than one raw reading on the height, and the rate held to a few cm/s.
  EXPECT_LT(e.height_rms, kNoiseM);
  EXPECT_LT(e.height_max, 4 * kNoiseM);
  EXPECT_LT(e.velocity_rms, 0.06);
  EXPECT_LT(e.velocity_max, 0.2);
  EXPECT_EQ(f.counters().gated, 0u);
}

INSTANTIATE_TEST_SUITE_P(SeedsAndRates, RangeFilterRamp,
                         ::testing::Combine(::testing::Values(1u, 2u, 3u),
                                            ::testing::Values(-0.4, -0.1, 0.0)));

class RangeFilterSine : public ::testing::TestWithParam<std::tuple<unsigned, double>> {};

TEST_P(RangeFilterSine, TracksHeavingDeck) {
  // The deck of the paper's scenario: 0.5 m peak to peak at 0.4-1.3 rad/s, the quad descending.
  const auto [seed, omega] = GetParam();
  RangeFilter f{RangeFilterConfig{}};
  const auto h = [w = omega](double t) { return 2.0 - 0.1 * t + 0.25 * std::sin(w * t); };
  const auto v = [w = omega](double t) { return -0.1 + 0.25 * w * std::cos(w * t); };
  const Errors e = run(h, v, 12.0, seed, f);
  EXPECT_LT(e.height_rms, kNoiseM);
  EXPECT_LT(e.height_max, 4 * kNoiseM);
  EXPECT_LT(e.velocity_rms, 0.08);
  EXPECT_LT(e.velocity_max, 0.25);
}

INSTANTIATE_TEST_SUITE_P(SeedsAndFrequencies, RangeFilterSine,
                         ::testing::Combine(::testing::Values(11u, 12u, 13u),
                                            ::testing::Values(0.4, 0.8, 1.3)));

TEST(RangeFilter, RefusesSpikesByTheGate) {
  RangeFilter f{RangeFilterConfig{}};
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, kNoiseM);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int spikes = 0;
  for (int k = 0; k < 600; ++k) {
    const double t = k / kRateHz;
    const double truth = 2.0 + 0.2 * std::sin(0.8 * t);
    double z = truth + noise(rng);
    const bool spike = k > 10 && u(rng) < 0.08;
    if (spike) {
      z = truth + (u(rng) < 0.5 ? -1.0 : 1.0) * (0.3 + 1.2 * u(rng));  // multipath, late echoes
      ++spikes;
    }
    const RangeReject r = f.update(t, z);
    if (spike) EXPECT_EQ(r, RangeReject::kGate) << "spike at t=" << t << " accepted";
    if (k > 30) EXPECT_NEAR(f.estimate(t).height_m, truth, 0.04) << "t=" << t;
  }
  EXPECT_EQ(f.counters().gated, static_cast<std::uint64_t>(spikes));
  EXPECT_EQ(f.counters().reinit_step, 0u);
}

TEST(RangeFilter, RefusesOutOfRangeAndInvalidReadings) {
  RangeFilterConfig c;
  RangeFilter f{c};
  for (int k = 0; k < 30; ++k) f.update(k / kRateHz, 1.0);
  const RangeEstimate before = f.estimate(1.0);
  double t = 1.0;
  auto next = [&] { return t += 1.0 / kRateHz; };
  EXPECT_EQ(f.update(next(), 0.0), RangeReject::kBelowMin);            // HC-SR04: no echo
  EXPECT_EQ(f.update(next(), c.min_range_m), RangeReject::kBelowMin);  // at the minimum
  EXPECT_EQ(f.update(next(), -0.5), RangeReject::kBelowMin);
  EXPECT_EQ(f.update(next(), c.max_range_m), RangeReject::kAboveMax);  // HC-SR04: its maximum
  EXPECT_EQ(f.update(next(), 7.0), RangeReject::kAboveMax);
  EXPECT_EQ(f.update(next(), std::numeric_limits<double>::quiet_NaN()), RangeReject::kNotFinite);
  EXPECT_EQ(f.update(next(), std::numeric_limits<double>::infinity()), RangeReject::kNotFinite);
  EXPECT_EQ(f.update(t, 1.0), RangeReject::kOutOfOrder);        // same stamp again
  EXPECT_EQ(f.update(t - 0.5, 1.0), RangeReject::kOutOfOrder);  // backwards
  EXPECT_EQ(f.update(std::numeric_limits<double>::quiet_NaN(), 1.0), RangeReject::kOutOfOrder);
  const auto& n = f.counters();
  EXPECT_EQ(n.below_min, 3u);
  EXPECT_EQ(n.above_max, 2u);
  EXPECT_EQ(n.not_finite, 2u);
  EXPECT_EQ(n.out_of_order, 3u);
  EXPECT_EQ(n.accepted, 30u);
  EXPECT_EQ(n.readings, 40u);
  // None of them moved the state.
  EXPECT_DOUBLE_EQ(f.state()(0), before.height_m);
  // Since the last good reading 7 readings ago (0.23 s) nothing was accepted: still fresh, and
  // one reading more makes it stale.
  EXPECT_FALSE(f.estimate(t).stale);
  EXPECT_TRUE(f.estimate(t + 0.1).stale);
}

TEST(RangeFilter, PredictsThroughDropoutsAndGoesStale) {
  RangeFilterConfig c;
  RangeFilter f{c};
  const double rate = -0.3;
  for (int k = 0; k <= 90; ++k) f.update(k / kRateHz, 3.0 + rate * k / kRateHz);
  const double t0 = 90 / kRateHz;
  RangeEstimate prev = f.estimate(t0);
  ASSERT_TRUE(prev.valid);
  for (double dt = 0.05; dt < 0.95; dt += 0.05) {
    const RangeEstimate e = f.estimate(t0 + dt);
    EXPECT_GT(e.height_var_m2, prev.height_var_m2);  // the variance grows through the gap
    EXPECT_GT(e.velocity_var_m2ps2, prev.velocity_var_m2ps2);
    EXPECT_NEAR(e.height_m, 3.0 + rate * (t0 + dt), 0.03);  // constant-velocity prediction
    EXPECT_EQ(e.stale, dt > c.stale_timeout_s) << dt;
    EXPECT_EQ(e.valid, !e.stale) << dt;
    prev = e;
  }
  // Back after 0.9 s (< reinit_gap_s): the first reading is filtered, not a restart, and the
  // estimate is valid again at once.
  const double t1 = t0 + 0.9;
  EXPECT_EQ(f.update(t1, 3.0 + rate * t1), RangeReject::kNone);
  EXPECT_EQ(f.counters().reinit_start, 1u);
  EXPECT_TRUE(f.estimate(t1).valid);
}

TEST(RangeFilter, RestartsAfterALongGap) {
  RangeFilterConfig c;
  RangeFilter f{c};
  for (int k = 0; k < 30; ++k) f.update(k / kRateHz, 2.0);
  const double t = 1.0 + c.reinit_gap_s + 0.5;
  // Far from any prediction: accepted as a restart, not gated.
  EXPECT_EQ(f.update(t, 0.6), RangeReject::kNone);
  EXPECT_EQ(f.counters().reinit_start, 2u);
  EXPECT_DOUBLE_EQ(f.estimate(t).height_m, 0.6);
  EXPECT_DOUBLE_EQ(f.estimate(t).velocity_mps, 0.0);
  // Not valid until min_updates_for_valid readings were accepted after the restart.
  EXPECT_FALSE(f.estimate(t).valid);
  for (int k = 1; k < c.min_updates_for_valid; ++k) f.update(t + k / kRateHz, 0.6);
  EXPECT_TRUE(f.estimate(t + (c.min_updates_for_valid - 1) / kRateHz).valid);
}

TEST(RangeFilter, AcceptsARealStepAfterConsistentRejections) {
  // Flying over the deck edge: the range drops from 2.0 m (sea) to 1.2 m (deck) at once.
  RangeFilterConfig c;
  RangeFilter f{c};
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, kNoiseM);
  int k = 0;
  for (; k < 60; ++k) f.update(k / kRateHz, 2.0 + noise(rng));
  int accepted_at = -1;
  for (int i = 0; i < 20; ++i, ++k) {
    const RangeReject r = f.update(k / kRateHz, 1.2 + noise(rng));
    if (r == RangeReject::kNone && accepted_at < 0) accepted_at = i;
  }
  EXPECT_EQ(accepted_at, c.reinit_after_rejections - 1);
  EXPECT_EQ(f.counters().reinit_step, 1u);
  EXPECT_EQ(f.counters().gated, static_cast<std::uint64_t>(c.reinit_after_rejections - 1));
  EXPECT_NEAR(f.estimate(k / kRateHz).height_m, 1.2, 0.03);
}

TEST(RangeFilter, ScatteredSpikesNeverRestartIt) {
  RangeFilterConfig c;
  RangeFilter f{c};
  for (int k = 0; k < 60; ++k) f.update(k / kRateHz, 2.0);
  // Ten spikes in a row that disagree with one another (spread > reinit_spread_m).
  for (int k = 60; k < 70; ++k) {
    EXPECT_EQ(f.update(k / kRateHz, (k % 2) ? 0.5 : 3.5), RangeReject::kGate);
  }
  EXPECT_EQ(f.counters().reinit_step, 0u);
  EXPECT_NEAR(f.estimate(70 / kRateHz).height_m, 2.0, 0.01);
}

TEST(RangeFilter, TiltCorrection) {
  const Eigen::Quaterniond roll30(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(deckland::tiltCorrectedRange(2.0, roll30), 2.0 * std::cos(M_PI / 6), 1e-12);
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(deckland::tiltCorrectedRange(2.0, yaw), 2.0, 1e-12);

  RangeFilterConfig c;
  RangeFilter with{c};
  c.tilt_correction = false;
  RangeFilter without{c};
  const Eigen::Quaterniond pitch20(Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY()));
  for (int k = 0; k < 10; ++k) {
    with.update(k / kRateHz, 2.0, pitch20);
    without.update(k / kRateHz, 2.0, pitch20);
  }
  EXPECT_NEAR(with.estimate(0.3).height_m, 2.0 * std::cos(0.35), 1e-6);
  EXPECT_NEAR(without.estimate(0.3).height_m, 2.0, 1e-6);
  // Over max_tilt_rad the reading is refused.
  const Eigen::Quaterniond steep(Eigen::AngleAxisd(c.max_tilt_rad + 0.1, Eigen::Vector3d::UnitX()));
  EXPECT_EQ(with.update(1.0, 2.0, steep), RangeReject::kTilted);
  EXPECT_EQ(with.counters().tilted, 1u);
}

TEST(RangeFilter, NotValidBeforeStart) {
  RangeFilter f{RangeFilterConfig{}};
  const RangeEstimate e = f.estimate(1.0);
  EXPECT_FALSE(e.valid);
  EXPECT_TRUE(e.stale);
}

TEST(RangeFilter, ConfigIsValidated) {
  auto refusal = [](const std::function<void(RangeFilterConfig&)>& edit) {
    RangeFilterConfig c;
    edit(c);
    try {
      c.validate();
    } catch (const deckland::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NO_THROW(RangeFilterConfig{}.validate());
  EXPECT_NE(
      refusal([](auto& c) { c.measurement_std_m = 0; }).find("range_filter.measurement_std_m"),
      std::string::npos);
  EXPECT_NE(refusal([](auto& c) { c.min_range_m = 5; }).find("range_filter.min_range_m"),
            std::string::npos);
  EXPECT_NE(refusal([](auto& c) { c.gate_sigma = std::nan(""); }).find("gate_sigma"),
            std::string::npos);
  EXPECT_NE(refusal([](auto& c) { c.reinit_after_rejections = 1; }).find("reinit_after_rejections"),
            std::string::npos);
  EXPECT_THROW(RangeFilter([] {
                 RangeFilterConfig c;
                 c.stale_timeout_s = -1;
                 return c;
               }()),
               deckland::InputError);
}
