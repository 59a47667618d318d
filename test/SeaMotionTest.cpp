#include <gtest/gtest.h>

#include <cmath>

#include "deckland_sim/sea.h"

using namespace deckland::sim;

namespace {
struct SeaCase {
  double wind, lo, hi, pp, roll, pitch;
  std::uint64_t seed;
};
void PrintTo(const SeaCase& c, std::ostream* os) {
  *os << "wind" << c.wind << "_pp" << c.pp << "_seed" << c.seed;
}
class SeaMotionTest : public ::testing::TestWithParam<SeaCase> {
 protected:
  SeaConfig sea() const {
    SeaConfig c;
    c.wind_speed_mps = GetParam().wind;
    c.band_radps = {GetParam().lo, GetParam().hi};
    c.heave_peak_to_peak_m = GetParam().pp;
    c.roll_amplitude_deg = GetParam().roll;
    c.pitch_amplitude_deg = GetParam().pitch;
    return c;
  }
};
// |DFT| of heave at w over [0, T], normalised as an amplitude.
double amplitudeAt(const SeaMotion& s, double w, double T) {
  double re = 0, im = 0, dt = 0.05;
  int n = 0;
  for (double t = 0; t < T; t += dt, ++n) {
    const double h = s.at(t).heave_m;
    re += h * std::cos(w * t);
    im += h * std::sin(w * t);
  }
  return 2 * std::hypot(re, im) / n;
}
}  // namespace

TEST_P(SeaMotionTest, PeakToPeakAndAmplitudesHoldOverTheRun) {
  const double T = 240;
  SeaMotion s(sea(), VesselConfig{}, T, GetParam().seed);
  double hmin = 1e9, hmax = -1e9, rmax = 0, pmax = 0;
  for (double t = 0; t <= T; t += 0.005) {
    const DeckState d = s.at(t);
    hmin = std::min(hmin, d.heave_m);
    hmax = std::max(hmax, d.heave_m);
    rmax = std::max(rmax, std::abs(d.roll_rad));
    pmax = std::max(pmax, std::abs(d.pitch_rad));
  }
  EXPECT_NEAR(hmax - hmin, GetParam().pp, 0.002 * GetParam().pp + 1e-9);
  EXPECT_NEAR(rmax * 180 / M_PI, GetParam().roll, 0.01 * GetParam().roll + 1e-9);
  EXPECT_NEAR(pmax * 180 / M_PI, GetParam().pitch, 0.01 * GetParam().pitch + 1e-9);
}

TEST_P(SeaMotionTest, ComponentsLieInTheBandWithPiersonMoskowitzAmplitudes) {
  SeaMotion s(sea(), VesselConfig{}, 240, GetParam().seed);
  const auto& w = s.frequencies();
  const auto& a = s.amplitudes();
  ASSERT_EQ(w.size(), 64u);
  const double dw = (GetParam().hi - GetParam().lo) / w.size();
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_GE(w[i], GetParam().lo);
    EXPECT_LE(w[i], GetParam().hi);
    EXPECT_NEAR(a[i], std::sqrt(2 * piersonMoskowitz(w[i], GetParam().wind) * dw), 1e-12);
  }
}

TEST_P(SeaMotionTest, HeaveSpectrumHasNoEnergyOutsideTheBand) {
  const double T = 600;
  SeaMotion s(sea(), VesselConfig{}, T, GetParam().seed);
  double inside = 0, outside = 0;
  for (double w = GetParam().lo + 0.05; w < GetParam().hi; w += 0.05)
    inside = std::max(inside, amplitudeAt(s, w, T));
  for (double w : {0.1, 0.2, GetParam().hi + 0.3, GetParam().hi + 0.8, 3.0})
    outside = std::max(outside, amplitudeAt(s, w, T));
  EXPECT_LT(outside, 0.15 * inside);
}

TEST_P(SeaMotionTest, VelocitiesAreTheDerivativesOfThePose) {
  VesselConfig v;
  v.speed_mps = 1.5;
  v.heading_deg = 30;
  SeaMotion s(sea(), v, 240, GetParam().seed);
  const double h = 1e-5;
  for (double t : {3.0, 47.5, 120.25}) {
    const DeckState a = s.at(t - h), b = s.at(t + h), c = s.at(t);
    const Eigen::Vector3d v_fd = (b.wMd.translation() - a.wMd.translation()) / (2 * h);
    EXPECT_LT((v_fd - c.velocity_w).norm(), 1e-5);
    const Eigen::AngleAxisd dR(b.wMd.linear() * a.wMd.linear().transpose());
    const Eigen::Vector3d w_fd = dR.axis() * dR.angle() / (2 * h);
    EXPECT_LT((w_fd - c.angular_velocity_w).norm(), 1e-4);
  }
  // The pad moves along the heading at the vessel's speed.
  const Eigen::Vector3d d = s.at(10).wMd.translation() - s.at(0).wMd.translation();
  EXPECT_NEAR(d.x(), 15 * std::cos(M_PI / 6), 1e-9);
  EXPECT_NEAR(d.y(), 15 * std::sin(M_PI / 6), 1e-9);
  // The pad's x axis (the bow) points along the heading, up to roll and pitch.
  const Eigen::Vector3d bow = s.at(5).wMd.linear().col(0);
  EXPECT_NEAR(std::atan2(bow.y(), bow.x()), M_PI / 6, 0.06);
}

TEST_P(SeaMotionTest, SumsHoldToTheDirectFormula) {
  // at() takes cos(w_i t + phi_i) by angle addition from cos and sin of w_i t, shared by heave,
  // roll and pitch: the same sums as the direct formula to rounding.
  SeaMotion s(sea(), VesselConfig{}, 240, GetParam().seed);
  const auto& w = s.frequencies();
  const auto& a = s.amplitudes();
  const double scale[3] = {s.heaveScale(), s.rollScale(), s.pitchScale()};
  for (double t = 0; t <= 240; t += 0.1237) {
    double v[3] = {0, 0, 0}, dv[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (std::size_t i = 0; i < w.size(); ++i) {
        v[k] += scale[k] * a[i] * std::cos(w[i] * t + s.phases(k)[i]);
        dv[k] -= scale[k] * a[i] * w[i] * std::sin(w[i] * t + s.phases(k)[i]);
      }
    const DeckState d = s.at(t);
    SCOPED_TRACE("t " + std::to_string(t));
    EXPECT_NEAR(d.heave_m, v[0], 1e-12);
    EXPECT_NEAR(d.roll_rad, v[1], 1e-12);
    EXPECT_NEAR(d.pitch_rad, v[2], 1e-12);
    EXPECT_NEAR(d.velocity_w.z(), dv[0], 1e-12);
    // Heading 0, no turn: w = droll ex + Rx(roll) dpitch ey.
    EXPECT_NEAR(d.angular_velocity_w.x(), dv[1], 1e-12);
    EXPECT_NEAR(d.angular_velocity_w.y(), std::cos(v[1]) * dv[2], 1e-12);
  }
}

TEST(SeaMotion, SameSeedSameSeaOtherSeedOtherSea) {
  SeaMotion a(SeaConfig{}, VesselConfig{}, 240, 3), b(SeaConfig{}, VesselConfig{}, 240, 3),
      c(SeaConfig{}, VesselConfig{}, 240, 4);
  EXPECT_EQ(a.at(12.3).heave_m, b.at(12.3).heave_m);
  EXPECT_NE(a.at(12.3).heave_m, c.at(12.3).heave_m);
  EXPECT_NEAR(a.at(0).wMd.translation().z(), 0.5 + a.at(0).heave_m, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Seas, SeaMotionTest,
                         ::testing::Values(SeaCase{7.0, 0.4, 1.3, 0.5, 3.0, 3.0, 1},
                                           SeaCase{7.0, 0.4, 1.3, 0.5, 3.0, 3.0, 99},
                                           SeaCase{10.0, 0.4, 1.3, 1.0, 6.0, 6.0, 5},
                                           SeaCase{4.0, 0.5, 1.0, 0.1, 1.0, 0.5, 17}));
