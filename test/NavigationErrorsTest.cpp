// The navigation model's error processes on their own: the GPS glitch (absorbed, then recovered)
// and the smooth drift of the barometer's height (bounded by its 1-sigma over a long run).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "deckland_sim/navigation.h"
#include "deckland_sim/navigation_errors.h"

using namespace deckland::sim;

namespace {
GlitchConfig oneMetreGlitches() {
  GlitchConfig c;
  c.rate_per_min = 1.0;
  c.step_m = 1.0;
  c.absorb_s = 3.0;
  c.recover_s = 5.0;
  return c;
}
}  // namespace

TEST(GpsGlitchTest, TheEstimateAbsorbsTheStepAndRecovers) {
  const GlitchConfig c = oneMetreGlitches();
  std::mt19937_64 rng(11);
  GpsGlitches g(c, rng);
  const double dt = 0.01;
  double onset = -1, peak_t = -1, peak = 0, end = -1;
  Eigen::Vector3d step_dir = Eigen::Vector3d::Zero();
  for (int k = 0; k < 60000 && end < 0; ++k) {  // up to 10 min
    const double t = k * dt;
    g.advance(t, rng);
    const double m = g.offset().norm();
    EXPECT_EQ(g.offset().z(), 0.0);  // a horizontal jump
    if (onset < 0 && m > 0) {
      onset = t;
      step_dir = g.offset().normalized();
    }
    if (onset >= 0 && m > peak) {
      peak = m;
      peak_t = t;
    }
    if (onset >= 0 && t > onset + 0.5 && m == 0) end = t;
    // The offset moves along one direction: the jump's.
    if (onset >= 0 && m > 1e-6) EXPECT_GT(g.offset().normalized().dot(step_dir), 1 - 1e-9);
  }
  ASSERT_GE(onset, 0) << "no glitch within 10 min at 1 per minute";
  EXPECT_NEAR(peak, c.step_m, 1e-3);                // the whole step is absorbed
  EXPECT_NEAR(peak_t - onset, c.absorb_s, 2 * dt);  // over absorb_s
  ASSERT_GT(end, 0) << "the estimate never recovered";
  EXPECT_NEAR(end - onset, c.absorb_s + c.recover_s, 2 * dt);  // then back over recover_s
  EXPECT_EQ(g.count(), 1);
}

TEST(GpsGlitchTest, TheRateIsTheDerivativeOfTheOffset) {
  std::mt19937_64 rng(3);
  GpsGlitches g(oneMetreGlitches(), rng);
  const double dt = 0.001;
  g.advance(0, rng);
  Eigen::Vector3d last = g.offset(), last_rate = g.rate();
  double max_rate = 0, max_mismatch = 0;
  for (int k = 1; k < 300000; ++k) {  // 300 s
    g.advance(k * dt, rng);
    const Eigen::Vector3d fd = (g.offset() - last) / dt;
    max_mismatch = std::max(max_mismatch, (fd - 0.5 * (g.rate() + last_rate)).norm());
    max_rate = std::max(max_rate, g.rate().norm());
    last = g.offset();
    last_rate = g.rate();
  }
  EXPECT_GT(max_rate, 0.3);  // glitches happened: 1 m over 3 s peaks at pi / 6 m/s
  EXPECT_LT(max_mismatch, 1e-3);
}

TEST(GpsGlitchTest, OnsetsFollowTheirRate) {
  // 1 per minute, each 8 s long, the clock stopped during a glitch: one every 68 s on average,
  // about 53 in an hour (Poisson: sigma about 7).
  std::mt19937_64 rng(5);
  GpsGlitches g(oneMetreGlitches(), rng);
  for (int k = 0; k <= 3600 * 50; ++k) g.advance(k * 0.02, rng);
  EXPECT_GT(g.count(), 53 - 21);
  EXPECT_LT(g.count(), 53 + 21);
  GlitchConfig off = oneMetreGlitches();
  off.rate_per_min = 0;
  GpsGlitches none(off, rng);
  for (int k = 0; k <= 3600; ++k) none.advance(k * 1.0, rng);
  EXPECT_EQ(none.count(), 0);
  EXPECT_TRUE(none.offset().isZero());
}

TEST(BaroDriftTest, TheHeightDriftIsBoundedByItsSigma) {
  StateEstimateConfig c;
  c.position_noise_m = 0;
  c.velocity_noise_mps = 0;
  c.attitude_noise_deg = 0;
  c.baro_drift_m = 0.5;
  c.baro_tau_s = 60;
  NavigationModel nav(c, 21);
  QuadTruth x;
  double sum = 0, sum2 = 0, max_abs = 0;
  int n = 0;
  for (int k = 0; k <= 20000 * 10; ++k) {  // 20000 s at 10 Hz: about 170 correlation times
    nav.step(k * 0.1, x, true);
    const Eigen::Vector3d e = nav.estimate().position_w - x.position_w;
    EXPECT_EQ(e.x(), 0.0);
    EXPECT_EQ(e.y(), 0.0);
    sum += e.z();
    sum2 += e.z() * e.z();
    max_abs = std::max(max_abs, std::abs(e.z()));
    ++n;
  }
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sigma, c.baro_drift_m, 0.2 * c.baro_drift_m);
  EXPECT_LT(std::abs(mean), 0.25 * c.baro_drift_m);
  EXPECT_LT(max_abs, 5 * c.baro_drift_m);
  EXPECT_GT(max_abs, 1.5 * c.baro_drift_m);  // it does drift
}
