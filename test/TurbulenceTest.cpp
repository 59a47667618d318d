// DrydenTurbulence (deckland_sim/turbulence.h): the low-altitude law of MIL-F-8785C /
// MIL-HDBK-1797, the variance and the autocorrelation of each realised component against the
// standard's, the axes, the advection speed, and the seed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "deckland_sim/turbulence.h"

using namespace deckland::sim;

namespace {
constexpr double kFt = 0.3048;

struct Series {
  std::vector<double> u, v, w;
};

// n steps of dt at a fixed height and advection speed; W20 = 8 m/s, the mean wind along map x.
Series series(std::uint64_t seed, double height_m, double speed_mps, double dt_s, long n) {
  DrydenTurbulence t(8.0, Eigen::Vector2d(5, 0), 1.0, seed);
  Series s;
  s.u.reserve(n);
  s.v.reserve(n);
  s.w.reserve(n);
  for (long i = 0; i < n; ++i) {
    t.stepAtSpeed(dt_s, height_m, speed_mps);
    s.u.push_back(t.uvw_mps().x());
    s.v.push_back(t.uvw_mps().y());
    s.w.push_back(t.uvw_mps().z());
  }
  return s;
}

double variance(const std::vector<double>& x) {
  double m = 0, m2 = 0;
  for (double a : x) m += a;
  m /= x.size();
  for (double a : x) m2 += (a - m) * (a - m);
  return m2 / x.size();
}

// The sample autocorrelation at `lag` steps, normalised by the sample variance.
double autocorrelation(const std::vector<double>& x, long lag_steps) {
  const std::size_t lag = static_cast<std::size_t>(lag_steps);
  double m = 0;
  for (double a : x) m += a;
  m /= x.size();
  double r = 0;
  for (std::size_t i = 0; i + lag < x.size(); ++i) r += (x[i] - m) * (x[i + lag] - m);
  return r / (x.size() - lag) / variance(x);
}

// The standard's normalised autocorrelations at the distance V tau = s L.
double rhoU(double s) { return std::exp(-s); }
double rhoVW(double s) { return (1 - s / 2) * std::exp(-s); }

// A long series at 10 ft: V = 20 m/s, so that T_u = L_u / V = 1.15 s and T_w = 0.15 s; 25000 s
// hold about 2e4 correlation times of u (1-sigma of its sample variance about 1 %).
const Series& longSeries() {
  static const Series s = series(11, 10 * kFt, 20.0, 0.02, 1250000);
  return s;
}
}  // namespace

TEST(TurbulenceTest, TheIntensitiesAndScalesFollowTheLowAltitudeLaw) {
  // The formulas' values, worked out by hand: k = 0.177 + 0.000823 h, sigma_u / sigma_w =
  // k^-0.4, L_u = h / k^1.2 (feet).
  struct Expected {
    double h_ft, ratio, length_u_ft;
  };
  for (const Expected& e : {Expected{10, 1.962978, 75.63911}, Expected{100, 1.715849, 505.1693},
                            Expected{1000, 1.0, 1000.0}}) {
    SCOPED_TRACE(e.h_ft);
    const DrydenIntensity d = DrydenTurbulence::lowAltitude(e.h_ft * kFt, 8.0);
    EXPECT_NEAR(d.height_ft, e.h_ft, 1e-9);
    EXPECT_NEAR(d.sigma_w_mps, 0.8, 1e-12);  // 0.1 W20 at every height
    EXPECT_NEAR(d.sigma_u_mps / d.sigma_w_mps, e.ratio, 1e-5);
    EXPECT_DOUBLE_EQ(d.sigma_v_mps, d.sigma_u_mps);
    EXPECT_NEAR(d.length_w_m, e.h_ft * kFt, 1e-9);  // L_w = h
    EXPECT_NEAR(d.length_u_m / kFt, e.length_u_ft, 1e-3);
    EXPECT_DOUBLE_EQ(d.length_v_m, d.length_u_m);
  }
  // At 1000 ft the turbulence is isotropic; the law is clamped to [10, 1000] ft.
  const DrydenIntensity top = DrydenTurbulence::lowAltitude(1000 * kFt, 8.0);
  EXPECT_NEAR(top.sigma_u_mps, top.sigma_w_mps, 1e-12);
  EXPECT_NEAR(top.length_u_m, top.length_w_m, 1e-9);
  const DrydenIntensity low = DrydenTurbulence::lowAltitude(0.5, 8.0);
  const DrydenIntensity ten = DrydenTurbulence::lowAltitude(10 * kFt, 8.0);
  EXPECT_DOUBLE_EQ(low.height_ft, 10.0);
  EXPECT_DOUBLE_EQ(low.sigma_u_mps, ten.sigma_u_mps);
  EXPECT_DOUBLE_EQ(low.length_u_m, ten.length_u_m);
  EXPECT_DOUBLE_EQ(DrydenTurbulence::lowAltitude(2000 * kFt, 8.0).length_u_m, top.length_u_m);
  // Intensities grow in proportion to W20.
  EXPECT_NEAR(DrydenTurbulence::lowAltitude(30.0, 4.0).sigma_u_mps * 2,
              DrydenTurbulence::lowAltitude(30.0, 8.0).sigma_u_mps, 1e-12);
}

TEST(TurbulenceTest, EachComponentsVarianceIsTheStandardsSigmaSquared) {
  const Series& s = longSeries();
  const DrydenIntensity d = DrydenTurbulence::lowAltitude(10 * kFt, 8.0);
  EXPECT_NEAR(variance(s.u) / (d.sigma_u_mps * d.sigma_u_mps), 1.0, 0.04);
  EXPECT_NEAR(variance(s.v) / (d.sigma_v_mps * d.sigma_v_mps), 1.0, 0.04);
  EXPECT_NEAR(variance(s.w) / (d.sigma_w_mps * d.sigma_w_mps), 1.0, 0.04);
}

TEST(TurbulenceTest, TheVarianceHoldsAtThePhysicsStep) {
  // 400 Hz: steps of V dt / L of 0.002 to 0.02, where the step's noise comes from the series.
  // 3000 s are about 2e4 correlation times of w.
  const Series s = series(12, 10 * kFt, 20.0, 0.0025, 1200000);
  const DrydenIntensity d = DrydenTurbulence::lowAltitude(10 * kFt, 8.0);
  EXPECT_NEAR(variance(s.w) / (d.sigma_w_mps * d.sigma_w_mps), 1.0, 0.04);
  // The autocorrelation of w at 0.5, 1 and 2 T_w.
  const double T_w = d.length_w_m / 20.0;
  for (double k : {0.5, 1.0, 2.0}) {
    SCOPED_TRACE(k);
    const long lag = std::lround(k * T_w / 0.0025);
    EXPECT_NEAR(autocorrelation(s.w, lag), rhoVW(lag * 0.0025 / T_w), 0.03);
  }
}

TEST(TurbulenceTest, TheAutocorrelationsAreTheStandardsDrydenForms) {
  const Series& s = longSeries();
  const double dt = 0.02, V = 20.0;
  const DrydenIntensity d = DrydenTurbulence::lowAltitude(10 * kFt, 8.0);
  // Lags of 0.25 to 3 scale lengths (V tau / L): the second-order forms cross zero at 2 L and go
  // negative beyond, where a first-order (Ornstein-Uhlenbeck) process stays at exp(-s) > 0.
  for (double k : {0.25, 0.5, 1.0, 2.0, 3.0}) {
    SCOPED_TRACE(k);
    const long lag_u = std::lround(k * d.length_u_m / (V * dt));
    const long lag_w = std::lround(k * d.length_w_m / (V * dt));
    const double su = lag_u * V * dt / d.length_u_m, sw = lag_w * V * dt / d.length_w_m;
    EXPECT_NEAR(autocorrelation(s.u, lag_u), rhoU(su), 0.035);
    EXPECT_NEAR(autocorrelation(s.v, lag_u), rhoVW(su), 0.035);
    EXPECT_NEAR(autocorrelation(s.w, lag_w), rhoVW(sw), 0.035);
  }
  // The shapes told apart: v at one scale length is half of u's.
  const long lag = std::lround(d.length_u_m / (V * dt));
  EXPECT_LT(autocorrelation(s.v, lag), 0.6 * autocorrelation(s.u, lag));
}

TEST(TurbulenceTest, TheRealisedIntensitiesFollowTheAltitude) {
  // At 1000 ft (L = 305 m for all three) the components are isotropic at sigma = 0.1 W20; at
  // 100 ft the horizontal ones are k^-0.4 = 1.72 times the vertical one. V = 20 m/s, steps of
  // 0.5 s, 2e4 correlation times of L / V = 15 s.
  const Series top = series(13, 1000 * kFt, 20.0, 0.5, 600000);
  for (const std::vector<double>* c : {&top.u, &top.v, &top.w})
    EXPECT_NEAR(variance(*c) / (0.8 * 0.8), 1.0, 0.05);
  const Series mid = series(14, 100 * kFt, 20.0, 0.1, 1600000);
  const DrydenIntensity d = DrydenTurbulence::lowAltitude(100 * kFt, 8.0);
  EXPECT_NEAR(std::sqrt(variance(mid.u)) / d.sigma_u_mps, 1.0, 0.03);
  EXPECT_NEAR(std::sqrt(variance(mid.w)) / 0.8, 1.0, 0.03);
  EXPECT_NEAR(std::sqrt(variance(mid.u) / variance(mid.w)), 1.715849, 0.08);
}

TEST(TurbulenceTest, TheComponentsAreTurnedIntoTheMeanWindsAxes) {
  DrydenTurbulence north(8.0, Eigen::Vector2d(0, 6), 1.0, 3);   // the wind blows along map y
  DrydenTurbulence calm(8.0, Eigen::Vector2d::Zero(), 1.0, 3);  // no mean wind: u along map x
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d n = north.stepAtSpeed(0.01, 3.0, 6.0);
    const Eigen::Vector3d c = calm.stepAtSpeed(0.01, 3.0, 6.0);
    const Eigen::Vector3d uvw = north.uvw_mps();
    EXPECT_NEAR(n.x(), -uvw.y(), 1e-12);  // v to the left of the wind: map -x
    EXPECT_NEAR(n.y(), uvw.x(), 1e-12);
    EXPECT_EQ(n.z(), uvw.z());
    EXPECT_NEAR(c.x(), calm.uvw_mps().x(), 1e-12);
    EXPECT_NEAR(c.y(), calm.uvw_mps().y(), 1e-12);
  }
  EXPECT_GT(north.uvw_mps().cwiseAbs().minCoeff(), 0);
}

TEST(TurbulenceTest, TheAdvectionSpeedIsTheSpeedThroughTheMeanAirWithAFloor) {
  DrydenTurbulence t(8.0, Eigen::Vector2d(5, 0), 1.5, 1);
  EXPECT_DOUBLE_EQ(t.advectionSpeed(Eigen::Vector3d::Zero()), 5.0);  // hovering in the wind
  EXPECT_DOUBLE_EQ(t.advectionSpeed(Eigen::Vector3d(-3, 0, 0)), 8.0);
  EXPECT_DOUBLE_EQ(t.advectionSpeed(Eigen::Vector3d(5, 0, 4)), 4.0);  // climbing with the wind
  EXPECT_DOUBLE_EQ(t.advectionSpeed(Eigen::Vector3d(5, 0, 0)), 1.5);  // drifting with it: floor
  // step() flies at that speed: the same draws as stepAtSpeed() at it.
  DrydenTurbulence a(8.0, Eigen::Vector2d(5, 0), 1.5, 9), b(8.0, Eigen::Vector2d(5, 0), 1.5, 9);
  for (int i = 0; i < 50; ++i)
    EXPECT_EQ(a.step(0.01, 2.0, Eigen::Vector3d(-3, 0, 0)), b.stepAtSpeed(0.01, 2.0, 8.0));
  // A slower speed, a slower change: over 1 s the field moves by 8 m at 8 m/s, by 1.5 m at the
  // floor (0.5 m/s is raised to it): a mean square change of about 0.3 times as much.
  const auto meanSquareChange = [](double speed) {
    DrydenTurbulence t(8.0, Eigen::Vector2d(5, 0), 1.5, 21);
    double sum = 0;
    Eigen::Vector3d last = t.stepAtSpeed(1.0, 3.0, speed);
    for (int i = 0; i < 20000; ++i) {
      const Eigen::Vector3d now = t.stepAtSpeed(1.0, 3.0, speed);
      sum += (now - last).squaredNorm();
      last = now;
    }
    return sum / 20000;
  };
  EXPECT_LT(meanSquareChange(0.5), 0.7 * meanSquareChange(8.0));
}

TEST(TurbulenceTest, ASeedGivesOneSeriesAndAnotherSeedAnother) {
  const Series a = series(5, 3.0, 4.0, 0.0025, 4000), b = series(5, 3.0, 4.0, 0.0025, 4000);
  const Series c = series(6, 3.0, 4.0, 0.0025, 4000);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.w, b.w);
  EXPECT_NE(a.u, c.u);
  EXPECT_NE(a.w, c.w);
}
