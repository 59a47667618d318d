// Guidance laws: PI tracking eq. (3)-(4), vertical compensation eq. (5)-(6), growing circles,
// and the parameters' YAML.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "deckland/guidance/laws.h"
#include "deckland/guidance/params.h"
#include "deckland/input_error.h"

using deckland::GustFeedForward;
using deckland::GustFeedForwardParams;
using deckland::HorizontalPi;
using deckland::HorizontalPiParams;
using deckland::InspectionParams;
using deckland::InspectionPattern;
using deckland::VerticalParams;
using Eigen::Vector2d;

namespace {
HorizontalPiParams piParams(double kp, double ki, double max_corr = 10, double max_int = 10,
                            double max_offset = 20) {
  HorizontalPiParams p;
  p.kp = kp;
  p.ki_per_s = ki;
  p.max_correction_m = max_corr;
  p.max_integral_m = max_int;
  p.max_setpoint_offset_m = max_offset;
  return p;
}
}  // namespace

// --- eq. (3)-(4) ---------------------------------------------------------------------------------

TEST(GuidancePi, ProportionalTermOfEq4) {
  HorizontalPi pi(piParams(0.5, 0.0));
  const Vector2d pad(1.0, -2.0), vehicle(0.0, 0.0);
  const Vector2d sp = pi.step(pad, vehicle, 0.02);
  // p* = p_plat + Kp (p_plat - p_d)
  EXPECT_NEAR(sp.x(), 1.0 + 0.5 * 1.0, 1e-12);
  EXPECT_NEAR(sp.y(), -2.0 + 0.5 * -2.0, 1e-12);
  EXPECT_FALSE(pi.saturated());
}

TEST(GuidancePi, IntegralTermOfEq4) {
  HorizontalPi pi(piParams(0.0, 0.2));
  const Vector2d pad(0.5, 0.0), vehicle(0.0, 0.0);
  Vector2d sp;
  for (int k = 0; k < 10; ++k) sp = pi.step(pad, vehicle, 0.1);
  // int(e) = 0.5 m * 1 s; Ki int(e) = 0.1 m
  EXPECT_NEAR(pi.integral().x(), 0.5, 1e-12);
  EXPECT_NEAR(sp.x(), 0.5 + 0.1, 1e-12);
  EXPECT_NEAR(sp.y(), 0.0, 1e-12);
}

TEST(GuidancePi, OutputLimit) {
  HorizontalPi pi(piParams(1.0, 0.0, 0.3));
  const Vector2d sp = pi.step(Vector2d(2.0, 0.0), Vector2d::Zero(), 0.02);
  EXPECT_NEAR(sp.x(), 2.3, 1e-12);  // correction limited to 0.3 m
  EXPECT_TRUE(pi.saturated());
}

TEST(GuidancePi, SetpointOffsetLimit) {
  HorizontalPi pi(piParams(0.5, 0.0, 10, 10, 1.0));
  const Vector2d vehicle(1.0, 1.0);
  const Vector2d sp = pi.step(Vector2d(4.0, 5.0), vehicle, 0.02);
  EXPECT_NEAR((sp - vehicle).norm(), 1.0, 1e-12);
  EXPECT_NEAR((sp - vehicle).normalized().dot(Vector2d(3, 4).normalized()), 1.0, 1e-12);
  EXPECT_TRUE(pi.saturated());
}

TEST(GuidancePi, AntiWindupWhileSaturated) {
  // 10 s with the output limit active: the integral must not grow...
  HorizontalPi pi(piParams(1.0, 0.5, 0.4, 2.0));
  for (int k = 0; k < 500; ++k) pi.step(Vector2d(2.0, 0.0), Vector2d::Zero(), 0.02);
  EXPECT_TRUE(pi.saturated());
  EXPECT_NEAR(pi.integral().norm(), 0.0, 1e-12);
  // ...so that when the error reverses the correction follows at once.
  const Vector2d pad(0.0, 0.0);
  const Vector2d sp = pi.step(pad, Vector2d(0.1, 0.0), 0.02);
  EXPECT_LT((sp - pad).x(), 0.0);
}

TEST(GuidancePi, IntegralClamp) {
  HorizontalPi pi(piParams(0.0, 1.0, 10, 0.25));
  for (int k = 0; k < 1000; ++k) pi.step(Vector2d(0.2, 0.0), Vector2d::Zero(), 0.02);
  EXPECT_NEAR(pi.params().ki_per_s * pi.integral().norm(), 0.25, 1e-9);
  pi.reset();
  EXPECT_EQ(pi.integral().norm(), 0.0);
}

class GuidancePiMovingPad : public ::testing::TestWithParam<double> {};

TEST_P(GuidancePiMovingPad, IntegralRemovesTheLag) {
  // A pad moving at constant velocity, a first-order vehicle (tau = 0.5 s): the P law lags by a
  // constant offset, the PI law's integral drives it to zero.
  const double speed = GetParam();
  auto lag = [&](double ki) {
    HorizontalPi pi(piParams(0.3, ki, 2.0, 2.0, 5.0));
    Vector2d p(0, 0);
    const double dt = 0.02, tau = 0.5;
    Vector2d pad;
    for (int k = 0; k < 3000; ++k) {
      pad = Vector2d(speed * k * dt, 0.0);
      const Vector2d sp = pi.step(pad, p, dt);
      p += (sp - p) * (dt / tau);
    }
    return (pad - p).norm();
  };
  const double p_only = lag(0.0), with_i = lag(0.3);
  // P only: the lag tau v / (1 + Kp) of the first-order loop.
  EXPECT_NEAR(p_only, 0.5 * speed / 1.3, 0.03 * speed);
  // PI: what is left is the pad's travel in one control step (the measurement precedes the move).
  EXPECT_LT(with_i, 1.5 * 0.02 * speed);
}

INSTANTIATE_TEST_SUITE_P(Speeds, GuidancePiMovingPad, ::testing::Values(0.5, 1.0, 2.0));

// --- eq. (5)-(6), hand-computed -----------------------------------------------------------------

namespace {
VerticalParams vparams() {
  VerticalParams v;
  v.descent_gain_per_s = 0.5;
  v.min_descent_mps = 0.15;
  v.max_descent_mps = 0.5;
  v.kp_velocity = 1.0;
  v.max_lead_m = 1.0;
  v.max_down_speed_mps = 1.0;
  v.max_up_speed_mps = 1.5;
  return v;
}
}  // namespace

TEST(GuidanceVertical, DescentRateIsLinearInHeightWithinLimits) {
  const VerticalParams v = vparams();
  EXPECT_DOUBLE_EQ(deckland::descentRate(v, 0.8), -0.4);
  EXPECT_DOUBLE_EQ(deckland::descentRate(v, 0.1), -0.15);  // slowest
  EXPECT_DOUBLE_EQ(deckland::descentRate(v, 3.0), -0.5);   // fastest
}

TEST(GuidanceVertical, HandComputedEq5Eq6) {
  const VerticalParams v = vparams();
  // h = 0.8: v_desc = -0.4; v_rel = -0.2: e = -0.2; v* = -0.4 - 0.2 = -0.6
  auto c = deckland::verticalVelocity(v, 0.8, -0.2);
  EXPECT_NEAR(c.descent_rate_mps, -0.4, 1e-12);
  EXPECT_NEAR(c.velocity_mps, -0.6, 1e-12);
  // eq. (6) in the paper's form (from the vehicle's height, unit time): p* = 1.3 - 0.6 = 0.7
  EXPECT_NEAR(deckland::verticalSetpoint(v, 1.3, 1.3, c.velocity_mps, 1.0), 0.7, 1e-12);
  // h = 0.1, deck rising: v_rel = -0.5: e = -0.15 + 0.5 = 0.35; v* = 0.2; p* = 0.9 + 0.2 = 1.1
  c = deckland::verticalVelocity(v, 0.1, -0.5);
  EXPECT_NEAR(c.velocity_mps, 0.2, 1e-12);
  EXPECT_NEAR(deckland::verticalSetpoint(v, 0.9, 0.9, c.velocity_mps, 1.0), 1.1, 1e-12);
  // Deck at rest, vehicle already descending at the desired rate: v* = v_desc.
  c = deckland::verticalVelocity(v, 0.6, -0.3);
  EXPECT_NEAR(c.velocity_mps, -0.3, 1e-12);
  // Kp = 2: v* = -0.4 + 2 * (-0.2) = -0.8
  VerticalParams k2 = v;
  k2.kp_velocity = 2.0;
  EXPECT_NEAR(deckland::verticalVelocity(k2, 0.8, -0.2).velocity_mps, -0.8, 1e-12);
}

TEST(GuidanceVertical, SpeedLimits) {
  const VerticalParams v = vparams();
  // h = 2: v_desc = -0.5; v_rel = +0.3: v* = -0.5 - 0.8 = -1.3 -> limited to -1.0
  EXPECT_NEAR(deckland::verticalVelocity(v, 2.0, 0.3).velocity_mps, -1.0, 1e-12);
  // v_rel = -2: v* = -0.15 + 1.85 = 1.7 -> limited to 1.5
  EXPECT_NEAR(deckland::verticalVelocity(v, 0.1, -2.0).velocity_mps, 1.5, 1e-12);
}

TEST(GuidanceVertical, Eq6IntegratedAtTheControlRateWithinTheLead) {
  const VerticalParams v = vparams();
  // One 20 ms step: the setpoint moves by v* dt from where it was.
  EXPECT_NEAR(deckland::verticalSetpoint(v, 1.25, 1.3, -0.6, 0.02), 1.25 - 0.012, 1e-12);
  // Never further than max_lead_m from the vehicle (anti-windup), both ways.
  EXPECT_NEAR(deckland::verticalSetpoint(v, 0.2, 1.3, -0.6, 0.02), 1.3 - v.max_lead_m, 1e-12);
  EXPECT_NEAR(deckland::verticalSetpoint(v, 2.5, 1.3, 0.6, 0.02), 1.3 + v.max_lead_m, 1e-12);
  // A first-order vehicle of any time constant ends up moving at v*: the setpoint leads it by
  // v* tau, not by v* T.
  for (double tau : {0.25, 0.5, 1.0}) {
    double z = 2.0, sp = 2.0, vz = 0.0;
    for (int k = 0; k < 500; ++k) {
      sp = deckland::verticalSetpoint(v, sp, z, -0.3, 0.02);
      vz = (sp - z) / tau;
      z += vz * 0.02;
    }
    EXPECT_NEAR(vz, -0.3, 1e-3) << tau;
  }
}

// --- inspection: circles of growing radius -------------------------------------------------------

TEST(GuidanceInspection, GrowingCircleGeometry) {
  InspectionParams p;
  p.start_radius_m = 1.0;
  p.radius_step_m = 1.5;
  p.max_radius_m = 8.0;
  p.speed_mps = 1.0;
  InspectionPattern pattern(p);
  pattern.reset(M_PI / 2);
  EXPECT_NEAR((pattern.offset() - Vector2d(0.0, 1.0)).norm(), 0.0, 1e-12);  // starts at theta0
  const double dt = 0.01;
  Vector2d prev = pattern.offset();
  double prev_r = pattern.radius_m();
  int rev = 0;
  for (int k = 0; k < 20000 && pattern.radius_m() < 7.5; ++k) {
    const Vector2d o = pattern.step(dt);
    // Constant ground speed along the spiral.
    EXPECT_NEAR((o - prev).norm() / dt, p.speed_mps, 0.01 * p.speed_mps);
    // The radius grows monotonically, as r0 + step * theta / 2pi.
    EXPECT_GT(pattern.radius_m(), prev_r);
    EXPECT_NEAR(o.norm(), p.start_radius_m + p.radius_step_m * pattern.theta_rad() / (2 * M_PI),
                1e-9);
    if (pattern.revolutions() > rev) {
      rev = pattern.revolutions();
      // One revolution more: the radius grew by radius_step_m, back at the start angle.
      EXPECT_NEAR(o.norm(), p.start_radius_m + rev * p.radius_step_m, 0.01);
      EXPECT_NEAR(std::atan2(o.y(), o.x()), M_PI / 2, 0.02);
    }
    prev = o;
    prev_r = pattern.radius_m();
  }
  EXPECT_EQ(rev, 4);
  // Beyond max_radius_m the spiral starts again.
  for (int k = 0; k < 2000; ++k) pattern.step(dt);
  EXPECT_LT(pattern.radius_m(), p.max_radius_m);
  EXPECT_LT(pattern.radius_m(), 3.0);
}

// --- parameters
// -----------------------------------------------------------------------------------

TEST(GuidanceParams, DefaultsValidate) { EXPECT_NO_THROW(deckland::LandingConfig{}.validate()); }

// --- gust feed-forward -----------------------------------------------------------------------

namespace {
constexpr double kGustDt = 1.0 / 30.0;
constexpr double kG = 9.81;
Eigen::Quaterniond pitchedBy(double rad) {  // thrust (body z) tipped towards +x
  return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitY()));
}
struct GustRig {
  GustFeedForward ff{GustFeedForwardParams{}};
  double t = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  // Run for `s` seconds with the body pitched by `pitch` and the acceleration `a` (world).
  void fly(double s, double pitch, const Eigen::Vector3d& a = Eigen::Vector3d::Zero()) {
    for (double k = 0.0; k < s - 1e-9; k += kGustDt) {
      t += kGustDt;
      p += v * kGustDt + 0.5 * a * kGustDt * kGustDt;
      v += a * kGustDt;
      ff.update(t, p, v, pitchedBy(pitch));
    }
  }
};
}  // namespace

TEST(GuidanceGust, AnUnexplainedAccelerationIsPushedAgainstThenLeftToTheAutopilot) {
  GustRig r;
  r.fly(2.0, 0.0);  // hovering, level, still
  EXPECT_LT(r.ff.offset_w().norm(), 1e-12);
  // A wind pushing towards -x at 0.5 m/s^2, held by the autopilot: the thrust tips towards +x and
  // the vehicle does not accelerate. The unexplained acceleration is -0.5 m/s^2 in x.
  const double pitch = std::atan(0.5 / kG);
  r.fly(1.0, pitch);
  EXPECT_NEAR(r.ff.disturbance_mps2().x(), -0.5, 0.1);
  EXPECT_NEAR(r.ff.disturbance_mps2().y(), 0.0, 1e-12);
  // Fed forward against it: towards +x, 0.58 s^2 x 0.5 m/s^2 less what the washout took.
  EXPECT_GT(r.ff.offset_w().x(), 0.15);
  EXPECT_LT(r.ff.offset_w().x(), 0.58 * 0.5);
  EXPECT_NEAR(r.ff.offset_w().y(), 0.0, 1e-12);
  // Steady, it is the autopilot's integrator's: the offset washes out.
  r.fly(20.0, pitch);
  EXPECT_LT(r.ff.offset_w().norm(), 0.01);
  // Still observed (the Gauss-Markov model's decay towards zero leaves it a few per cent short).
  EXPECT_NEAR(r.ff.disturbance_mps2().x(), -0.5, 0.05);
  EXPECT_LT(r.ff.disturbanceStd_mps2(), 0.5);  // and known better than the prior
}

TEST(GuidanceGust, AnAccelerationTheThrustExplainsIsNoDisturbance) {
  GustRig r;
  r.fly(1.0, 0.0);
  // Tipped by 0.2 rad and accelerating as the thrust says, also climbing at 1 m/s^2 (the thrust
  // then exceeds the weight: (g + a_z) tan(pitch) horizontally; read with g alone it would leave
  // tan(0.2) = 0.2 m/s^2 unexplained).
  const double pitch = 0.2;
  r.fly(4.0, pitch, Eigen::Vector3d((kG + 1.0) * std::tan(pitch), 0.0, 1.0));
  EXPECT_LT(r.ff.disturbance_mps2().norm(), 0.02);
  EXPECT_LT(r.ff.offset_w().norm(), 0.01);
}

TEST(GuidanceGust, TheVelocityEstimatesNoiseIsNotDifferentiatedIntoTheSetpoint) {
  // At rest and level, a GPS-grade velocity estimate: 0.05 m/s of white noise at 50 Hz. Its
  // derivative is 3.5 m/s^2 of noise, which a low-pass of dv/dt (two 0.1 s stages) would leave
  // in the setpoint as about 9 cm RMS, 4.6 cm RMS over each second's mean (computed for that
  // design offline). The filter infers the disturbance from innovations instead: what the vehicle
  // follows, the offset's mean over each second, stays within a centimetre or two.
  GustFeedForward ff{GustFeedForwardParams{}};
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 0.05);
  double sum2 = 0.0, sum2_1s = 0.0;
  int count = 0, count_1s = 0;
  Eigen::Vector2d second = Eigen::Vector2d::Zero();
  for (int k = 1; k <= 50 * 120; ++k) {
    ff.update(k * 0.02, Eigen::Vector3d::Zero(), Eigen::Vector3d(n(rng), n(rng), n(rng)),
              pitchedBy(0.0));
    if (k <= 50 * 10) continue;
    sum2 += ff.offset_w().squaredNorm();
    ++count;
    second += ff.offset_w() / 50.0;
    if (k % 50 == 0) {
      sum2_1s += second.squaredNorm();
      ++count_1s;
      second.setZero();
    }
  }
  EXPECT_LT(std::sqrt(sum2 / count), 0.1);
  EXPECT_LT(std::sqrt(sum2_1s / count_1s), 0.02);
}

TEST(GuidanceGust, ContactsAreClampedAndBadOrGappedStatesRestartIt) {
  GustRig r;
  r.fly(1.0, 0.0);
  // Contacts' kicks, 30 m/s^2 for a sample each: the estimate is clamped to max_accel_mps2 (3),
  // the offset to max_offset_m (0.4 m).
  for (int k = 0; k < 30; ++k) {
    r.v.x() += 30.0 * kGustDt;
    r.fly(kGustDt, 0.0);
    EXPECT_LE(r.ff.disturbance_mps2().norm(), 3.0 + 1e-9);
    EXPECT_LE(r.ff.offset_w().norm(), 0.4 + 1e-9);
  }
  EXPECT_NEAR(r.ff.disturbance_mps2().norm(), 3.0, 1e-9);
  EXPECT_NEAR(r.ff.offset_w().norm(), 0.4, 1e-9);
  // The same state again is not a sample.
  const Eigen::Vector2d held = r.ff.offset_w();
  r.ff.update(r.t, r.p, r.v, pitchedBy(0.0));
  EXPECT_EQ(r.ff.offset_w(), held);
  // A NaN velocity restarts it: no offset until two good states.
  r.ff.update(r.t + kGustDt, r.p, Eigen::Vector3d(NAN, 0.0, 0.0), pitchedBy(0.0));
  EXPECT_EQ(r.ff.offset_w(), Eigen::Vector2d::Zero());
  // So does a gap over max_gap_s (0.5 s) or a stamp going backwards.
  GustRig g;
  g.fly(1.0, 0.0);
  g.fly(0.5, 0.3);  // a tilt change at rest: an offset
  ASSERT_GT(g.ff.offset_w().norm(), 0.05);
  g.t += 0.6;
  g.fly(kGustDt, 0.3);
  EXPECT_EQ(g.ff.offset_w(), Eigen::Vector2d::Zero());
  g.fly(0.5, 0.3);  // primed again, at the tilt it had: the estimate starts from zero
  g.fly(0.5, 0.0);  // and a tilt change: an offset again
  ASSERT_GT(g.ff.offset_w().norm(), 0.05);
  g.ff.update(g.t - 1.0, g.p, g.v, pitchedBy(0.0));
  EXPECT_EQ(g.ff.offset_w(), Eigen::Vector2d::Zero());
  // And a tilt over 60 degrees (no thrust model): restarted, not predicting blind.
  GustRig f;
  f.fly(1.0, 0.0);
  f.fly(0.5, 0.3);
  ASSERT_GT(f.ff.offset_w().norm(), 0.05);
  f.fly(kGustDt, 1.2);
  EXPECT_EQ(f.ff.offset_w(), Eigen::Vector2d::Zero());
  EXPECT_EQ(f.ff.disturbance_mps2(), Eigen::Vector2d::Zero());
}

TEST(GuidanceGust, AnOdometryWithoutItsTwistIsToldAndFeedsNothingForward) {
  // An odometry whose twist is left unfilled: the velocity reads exactly zero while the vehicle
  // flies a manoeuvre (pitched to accelerate towards +x at 1 m/s^2 from rest). Read as a
  // disturbance, the tilt would push the setpoint further along +x.
  GustRig r;
  r.fly(1.0, 0.0);
  const double pitch = std::atan(1.0 / kG);
  Eigen::Vector3d p = r.p, v = r.v;
  bool told = false;
  for (int k = 0; k < 60; ++k) {  // 2 s: 2 m flown
    r.t += kGustDt;
    p += v * kGustDt;
    v.x() += 1.0 * kGustDt;
    r.ff.update(r.t, p, Eigen::Vector3d::Zero(), pitchedBy(pitch));
    // Told once the zero velocity has moved over MissingVelocityCheck::kMove_m; from then on no
    // offset.
    if ((p - r.p).head<2>().norm() > deckland::MissingVelocityCheck::kMove_m + 0.05) {
      EXPECT_TRUE(r.ff.velocityMissing()) << "at " << (p - r.p).x() << " m";
    }
    told = told || r.ff.velocityMissing();
    if (told) EXPECT_EQ(r.ff.offset_w(), Eigen::Vector2d::Zero());
  }
  EXPECT_TRUE(told);
  // A velocity arrives: the observer runs again, and sees the same tilt at rest as a disturbance.
  r.p = p;
  r.v = Eigen::Vector3d(1e-3, 0.0, 0.0);
  r.fly(kGustDt, pitch);
  EXPECT_FALSE(r.ff.velocityMissing());
  r.fly(1.0, pitch);
  EXPECT_GT(r.ff.offset_w().x(), 0.1);
  // At rest (the position still), a zero velocity is a vehicle at rest, not a missing one.
  GustRig still;
  still.fly(3.0, 0.0);
  EXPECT_FALSE(still.ff.velocityMissing());
  // And reset() forgets it.
  r.ff.update(r.t + kGustDt, p + Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d::Zero(),
              pitchedBy(0.0));
  r.ff.update(r.t + 2 * kGustDt, p + Eigen::Vector3d(2.0, 0.0, 0.0), Eigen::Vector3d::Zero(),
              pitchedBy(0.0));
  ASSERT_TRUE(r.ff.velocityMissing());
  r.ff.reset();
  EXPECT_FALSE(r.ff.velocityMissing());
}

TEST(GuidanceGust, ConfigIsReadAndRefusedNamingTheField) {
  const deckland::LandingConfig c = deckland::parseLandingConfig(
      "gust_ff:\n  enabled: true\n  compliance_s2: 0.7\n  velocity_noise_mps: 0.02\n"
      "  disturbance_std_mps2: 0.8\n  disturbance_tau_s: 3\n  washout_tau_s: 4\n"
      "  max_accel_mps2: 2\n  max_offset_m: 0.3\n  max_gap_s: 0.25\n");
  EXPECT_TRUE(c.gust_ff.enabled);
  EXPECT_EQ(c.gust_ff.compliance_s2, 0.7);
  EXPECT_EQ(c.gust_ff.velocity_noise_mps, 0.02);
  EXPECT_EQ(c.gust_ff.disturbance_std_mps2, 0.8);
  EXPECT_EQ(c.gust_ff.disturbance_tau_s, 3.0);
  EXPECT_EQ(c.gust_ff.washout_tau_s, 4.0);
  EXPECT_EQ(c.gust_ff.max_accel_mps2, 2.0);
  EXPECT_EQ(c.gust_ff.max_offset_m, 0.3);
  EXPECT_EQ(c.gust_ff.max_gap_s, 0.25);
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, std::string>>{{"enabled", "maybe"},
                                                        {"compliance_s2", "0"},
                                                        {"velocity_noise_mps", "0"},
                                                        {"disturbance_std_mps2", "-1"},
                                                        {"disturbance_tau_s", "61"},
                                                        {"washout_tau_s", "121"},
                                                        {"max_accel_mps2", "nan"},
                                                        {"max_offset_m", "3"},
                                                        {"max_gap_s", "0"}}) {
    SCOPED_TRACE(key);
    try {
      deckland::parseLandingConfig("gust_ff:\n  " + key + ": " + value + "\n", "landing.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const deckland::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("landing.yaml:2: gust_ff." + key), std::string::npos)
          << e.what();
    }
  }
}

TEST(GuidanceParams, ShippedFileHoldsTheDefaults) {
  const deckland::LandingConfig f =
      deckland::loadLandingConfig(DECKLAND_SOURCE_DIR "/config/landing.yaml");
  const deckland::LandingConfig d;
#define SAME(x) EXPECT_EQ(f.x, d.x) << #x
  SAME(range_filter.measurement_std_m);
  SAME(range_filter.accel_std_mps2);
  SAME(range_filter.initial_velocity_std_mps);
  SAME(range_filter.min_range_m);
  SAME(range_filter.max_range_m);
  SAME(range_filter.gate_sigma);
  SAME(range_filter.stale_timeout_s);
  SAME(range_filter.reinit_gap_s);
  SAME(range_filter.reinit_after_rejections);
  SAME(range_filter.reinit_spread_m);
  SAME(range_filter.min_updates_for_valid);
  SAME(range_filter.tilt_correction);
  SAME(range_filter.max_tilt_rad);
  SAME(horizontal.kp);
  SAME(horizontal.ki_per_s);
  SAME(horizontal.max_correction_m);
  SAME(horizontal.max_integral_m);
  SAME(horizontal.max_setpoint_offset_m);
  SAME(gust_ff.enabled);
  SAME(gust_ff.compliance_s2);
  SAME(gust_ff.velocity_noise_mps);
  SAME(gust_ff.disturbance_std_mps2);
  SAME(gust_ff.disturbance_tau_s);
  SAME(gust_ff.washout_tau_s);
  SAME(gust_ff.max_accel_mps2);
  SAME(gust_ff.max_offset_m);
  SAME(gust_ff.max_gap_s);
  SAME(pbvs.lambda_per_s);
  SAME(pbvs.lead_time_s);
  SAME(pbvs.max_speed_mps);
  SAME(vertical.descent_gain_per_s);
  SAME(vertical.min_descent_mps);
  SAME(vertical.max_descent_mps);
  SAME(vertical.kp_velocity);
  SAME(vertical.max_lead_m);
  SAME(vertical.max_down_speed_mps);
  SAME(vertical.max_up_speed_mps);
  SAME(vertical.max_accel_mps2);
  SAME(inspection.start_radius_m);
  SAME(inspection.radius_step_m);
  SAME(inspection.max_radius_m);
  SAME(inspection.speed_mps);
  SAME(landing.horizontal_law);
  SAME(landing.max_tracking_altitude_m);
  SAME(landing.min_tracking_altitude_m);
  SAME(landing.altitude_tolerance_m);
  SAME(landing.approx_deck_height_m);
  SAME(landing.deck_height_tau_s);
  SAME(landing.vertical_speed_mps);
  SAME(landing.transit_speed_mps);
  SAME(landing.position_tolerance_m);
  SAME(landing.align_enter_m);
  SAME(landing.align_exit_m);
  SAME(landing.pad_timeout_s);
  SAME(landing.ascend_timeout_s);
  SAME(landing.landing_height_m);
  SAME(landing.cut_height_m);
  SAME(landing.max_deck_roll_rad);
  SAME(landing.max_deck_pitch_rad);
  SAME(landing.touchdown_align_m);
  SAME(landing.max_touchdown_speed_mps);
  SAME(landing.abort_backoff_m);
  SAME(landing.max_aborts);
  SAME(landing.max_attempt_s);
  SAME(landing.landing_pad_timeout_s);
  SAME(landing.compensation_pad_timeout_s);
  SAME(landing.range_timeout_s);
  SAME(landing.misalign_timeout_s);
  SAME(landing.reacquire_climb);
  SAME(pad_motion.enabled);
  SAME(pad_motion.accel_noise_mps2);
  SAME(pad_motion.min_pad_std_m);
  SAME(pad_motion.gps_noise_m);
  SAME(pad_motion.gps_accel_noise_mps2);
  SAME(pad_motion.initial_speed_std_mps);
  SAME(pad_motion.gate_chi2);
  SAME(pad_motion.max_outliers);
  SAME(pad_motion.reset_gap_s);
  SAME(pad_motion.max_track_std_m);
  SAME(pad_motion.max_ff_speed_mps);
  SAME(pad_motion.turn_window_s);
  SAME(pad_motion.min_turn_rate_dps);
  SAME(pad_motion.search);
  SAME(landing.control_period_max_s);
  SAME(mission.vertical_speed_mps);
  SAME(mission.altitude_tolerance_m);
  SAME(mission.position_tolerance_m);
  SAME(mission.settle_speed_mps);
  SAME(touchdown.gravity_mps2);
  SAME(touchdown.spike_mps2);
  SAME(touchdown.spike_hold_s);
  SAME(touchdown.max_imu_age_s);
  SAME(touchdown.thrust_window_s);
  SAME(touchdown.contact_thrust_ratio);
  SAME(touchdown.max_thrust_age_s);
  SAME(touchdown.range_agree_m);
  SAME(touchdown.confirm_timeout_s);
  SAME(touchdown.press_speed_mps);
  SAME(touchdown.press_max_height_m);
#undef SAME
}

TEST(GuidanceParams, ReadsValuesAndDefaultsTheRest) {
  const auto c = deckland::parseLandingConfig(
      "landing:\n  horizontal_law: pbvs\n  max_aborts: 5\nvertical:\n  kp_velocity: 2.5\n");
  EXPECT_EQ(c.landing.horizontal_law, deckland::HorizontalLaw::kPbvs);
  EXPECT_EQ(c.landing.max_aborts, 5);
  EXPECT_DOUBLE_EQ(c.vertical.kp_velocity, 2.5);
  EXPECT_DOUBLE_EQ(c.landing.cut_height_m, deckland::StateMachineParams{}.cut_height_m);
  EXPECT_NO_THROW(deckland::parseLandingConfig(""));  // an empty file is the defaults
}

namespace {
std::string refusal(const std::string& text) {
  try {
    deckland::parseLandingConfig(text, "landing.yaml");
  } catch (const deckland::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}
}  // namespace

TEST(GuidanceParams, RefusesBadFiles) {
  EXPECT_EQ(refusal("landing:\n  cut_height_m: 0.1\n  bogus: 1\n")
                .rfind("landing.yaml:3: landing.bogus: unknown key", 0),
            0u);
  EXPECT_EQ(refusal("vertical:\n  kp_velocity: 1\nsurprise: {}\n")
                .rfind("landing.yaml:3: surprise: unknown key", 0),
            0u);
  EXPECT_EQ(
      refusal("landing:\n  cut_height_m: low\n").rfind("landing.yaml:2: landing.cut_height_m", 0),
      0u);
  // Out of range: file, line and field, and what was expected.
  const std::string r = refusal("range_filter:\n  max_range_m: 4\n  min_range_m: 5\n");
  EXPECT_EQ(r.rfind("landing.yaml:3: range_filter.min_range_m: expected", 0), 0u) << r;
  const std::string l = refusal("landing:\n  horizontal_law: mpc\n");
  EXPECT_NE(l.find("landing.yaml:2: landing.horizontal_law: expected pi or pbvs"),
            std::string::npos)
      << l;
  EXPECT_NE(refusal("landing:\n  max_aborts: 2.5\n").find("landing.max_aborts"), std::string::npos);
  EXPECT_NE(refusal("landing:\n  landing_height_m: 0.05\n").find("landing.landing_height_m"),
            std::string::npos);
  EXPECT_NE(refusal("landing: [1, 2]\n").find("landing.yaml:1"), std::string::npos);
  EXPECT_THROW(deckland::loadLandingConfig("/nonexistent/landing.yaml"), deckland::InputError);
}
