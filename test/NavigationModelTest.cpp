// The navigation model (the autopilot's estimate): its white noise and bias, the delay, the
// velocity consistent with the position errors, the attitude bias, determinism per seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "deckland_sim/navigation.h"

using namespace deckland::sim;

namespace {
StateEstimateConfig noiseless() {
  StateEstimateConfig c;
  c.position_noise_m = 0;
  c.velocity_noise_mps = 0;
  c.attitude_noise_deg = 0;
  return c;
}
// Every error process on.
StateEstimateConfig everything() {
  StateEstimateConfig c;
  c.model = "gps";
  c.position_noise_m = 0.05;
  c.velocity_noise_mps = 0.05;
  c.bias_m = 0.5;
  c.delay_s = 0.05;
  c.glitch_rate_per_min = 2;
  c.baro_drift_m = 0.3;
  c.attitude_bias_deg = 0.5;
  c.yaw_bias_deg = 2;
  return c;
}
double angleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b) * 180 / M_PI;
}
}  // namespace

TEST(NavigationModelTest, MocapNoiseAndGpsBias) {
  StateEstimateConfig mocap;
  NavigationModel m(mocap, 5);
  QuadTruth x;
  x.position_w = Eigen::Vector3d(1, 2, 3);
  double s2 = 0;
  for (int i = 0; i < 5000; ++i) {
    m.step(i * 0.02, x, true);
    s2 += (m.vehicleState().position_w - x.position_w).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(s2 / 5000 / 3), mocap.position_noise_m, 0.0002);
  StateEstimateConfig gps;
  gps.model = "gps";
  gps.position_noise_m = 0.0;
  gps.bias_m = 0.5;
  NavigationModel g(gps, 5);
  // The bias wanders slowly: consecutive samples agree, far-apart ones do not.
  g.step(0.0, x, true);
  const Eigen::Vector3d a = g.vehicleState().position_w;
  g.step(0.02, x, true);
  const Eigen::Vector3d b = g.vehicleState().position_w;
  EXPECT_LT((a - b).norm(), 0.05);
  EXPECT_GT((a - x.position_w).norm(), 1e-3);
}

// The GPS-like estimate's bias: 1-sigma bias_m either way; second_order drifts slowly (an EKF's
// GPS-aided position), first_order jumps by 0.5 sqrt(2 dt / tau) m every step.
TEST(NavigationModelTest, SecondOrderBiasIsSmoothWithTheConfiguredSpread) {
  auto stats = [](const std::string& model) {
    StateEstimateConfig c = noiseless();
    c.model = "gps";
    c.bias_m = 0.5;
    c.bias_tau_s = 30.0;
    c.bias_model = model;
    QuadTruth x;
    double sum2 = 0, change2 = 0;
    int n = 0, m = 0;
    for (int run = 0; run < 40; ++run) {
      NavigationModel est(c, 100 + run);
      Eigen::Vector3d one_s_ago = Eigen::Vector3d::Zero();
      for (int k = 0; k <= 50 * 60; ++k) {  // 60 s at 50 Hz
        est.step(k * 0.02, x, true);
        sum2 += est.bias().squaredNorm() / 3;
        ++n;
        if (k % 50 == 0) {
          if (k > 0) {
            change2 += (est.bias() - one_s_ago).squaredNorm() / 3;
            ++m;
          }
          one_s_ago = est.bias();
        }
      }
    }
    return std::make_pair(std::sqrt(sum2 / n), std::sqrt(change2 / m));
  };
  const auto [sigma2, drift2] = stats("second_order");
  const auto [sigma1, drift1] = stats("first_order");
  EXPECT_NEAR(sigma2, 0.5, 0.15);
  EXPECT_NEAR(sigma1, 0.5, 0.15);
  EXPECT_NEAR(drift1, 0.5 * std::sqrt(2.0 / 30.0), 0.03);  // about 13 cm within 1 s
  EXPECT_LT(drift2, 0.04);                                 // a few cm within 1 s
  EXPECT_LT(drift2, drift1 / 3);
}

TEST(NavigationModelTest, TheDelayDelays) {
  // The truth moves along a sine; the estimate at t is the truth at t - delay_s.
  for (const double delay : {0.0, 0.1, 0.25}) {
    StateEstimateConfig c = noiseless();
    c.delay_s = delay;
    NavigationModel nav(c, 1);
    const double dt = 0.0025;
    double max_err = 0;
    for (int k = 0; k < 4000; ++k) {  // 10 s of physics steps, the estimate's rate 50 Hz
      const double t = k * dt;
      QuadTruth x;
      x.position_w = Eigen::Vector3d(std::sin(t), 0, 1);
      x.velocity_w = Eigen::Vector3d(std::cos(t), 0, 0);
      x.q_wb = Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitZ());
      nav.step(t, x, k % 8 == 0);
      if (t < delay + dt) continue;
      const double td = t - delay;
      const QuadState& e = nav.estimate();
      max_err = std::max(max_err, std::abs(e.position_w.x() - std::sin(td)));
      max_err = std::max(max_err, std::abs(e.velocity_w.x() - std::cos(td)));
      const Eigen::Quaterniond q_then(Eigen::AngleAxisd(0.3 * td, Eigen::Vector3d::UnitZ()));
      max_err = std::max(max_err, angleDeg(e.q_wb, q_then) * M_PI / 180);
      EXPECT_EQ(nav.vehicleState().stamp_s, t);  // stamped now: the delay is not in the stamp
    }
    EXPECT_LT(max_err, 1e-5) << "delay " << delay;
  }
  // And a delayed estimate is not the truth now.
  StateEstimateConfig c = noiseless();
  c.delay_s = 0.1;
  NavigationModel nav(c, 1);
  QuadTruth x;
  for (int k = 0; k <= 100; ++k) {
    x.position_w.x() = k * 0.01;  // 1 m/s
    nav.step(k * 0.01, x, true);
  }
  EXPECT_NEAR(nav.estimate().position_w.x(), x.position_w.x() - 0.1, 1e-9);
}

TEST(NavigationModelTest, TheVelocityIsTheRateOfThePositionErrors) {
  // Truth at rest; the position error is the bias, the glitches and the baro drift: the velocity
  // estimate follows their derivative (what an EKF fusing the IMU gives).
  StateEstimateConfig c = everything();
  c.position_noise_m = 0;
  c.velocity_noise_mps = 0;
  c.delay_s = 0;
  c.baro_tau_s = 20;
  NavigationModel nav(c, 8);
  QuadTruth x;
  const double dt = 0.02;
  nav.step(0, x, true);
  Eigen::Vector3d p = nav.estimate().position_w, v = nav.estimate().velocity_w;
  double max_v = 0, max_mismatch = 0;
  for (int k = 1; k < 50 * 300; ++k) {  // 300 s at 50 Hz
    nav.step(k * dt, x, true);
    const Eigen::Vector3d fd = (nav.estimate().position_w - p) / dt;
    max_mismatch = std::max(max_mismatch, (fd - 0.5 * (v + nav.estimate().velocity_w)).norm());
    p = nav.estimate().position_w;
    v = nav.estimate().velocity_w;
    max_v = std::max(max_v, v.norm());
  }
  EXPECT_GT(nav.glitchCount(), 2);
  EXPECT_GT(max_v, 0.2);
  EXPECT_LT(max_mismatch, 0.01);
}

TEST(NavigationModelTest, TheAttitudeBiasIsPerRunAndInTheWorldFrame) {
  StateEstimateConfig c = noiseless();
  c.attitude_bias_deg = 1.0;
  c.yaw_bias_deg = 3.0;
  QuadTruth x;
  x.q_wb = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX());
  double max_roll_pitch = 0, max_yaw = 0, n_differ = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    NavigationModel nav(c, seed);
    nav.step(0, x, true);
    const Eigen::Quaterniond e0 = nav.estimate().q_wb;
    nav.step(10, x, true);
    EXPECT_LT(angleDeg(nav.estimate().q_wb, e0), 1e-9);  // constant over the run
    const Eigen::Vector3d b = nav.attitudeBias();
    max_roll_pitch = std::max({max_roll_pitch, std::abs(b.x()), std::abs(b.y())});
    max_yaw = std::max(max_yaw, std::abs(b.z()));
    // estimate = R_bias (world) * truth
    const Eigen::Quaterniond R_bias = Eigen::AngleAxisd(b.z(), Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(b.y(), Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(b.x(), Eigen::Vector3d::UnitX());
    EXPECT_LT(angleDeg(nav.estimate().q_wb, R_bias * x.q_wb), 1e-9);
    n_differ += angleDeg(e0, x.q_wb) > 0.1;
  }
  EXPECT_GT(max_roll_pitch * 180 / M_PI, 0.5);
  EXPECT_LT(max_roll_pitch * 180 / M_PI, 4.0);
  EXPECT_GT(max_yaw * 180 / M_PI, 1.5);
  EXPECT_LT(max_yaw * 180 / M_PI, 12.0);
  EXPECT_GE(n_differ, 15);
}

TEST(NavigationModelTest, DeterministicPerSeed) {
  const StateEstimateConfig c = everything();
  auto trace = [&](std::uint64_t seed) {
    NavigationModel nav(c, seed);
    std::vector<double> out;
    QuadTruth x;
    for (int k = 0; k < 400 * 120; ++k) {  // 120 s of physics steps
      x.position_w.x() = 0.001 * k;
      nav.step(k * 0.0025, x, k % 8 == 0);
      if (k % 400 == 0) {
        const QuadState& e = nav.estimate();
        out.insert(out.end(), {e.position_w.x(), e.position_w.y(), e.position_w.z(),
                               e.velocity_w.x(), e.q_wb.x(), e.q_wb.w()});
      }
    }
    return out;
  };
  EXPECT_EQ(trace(4), trace(4));
  EXPECT_NE(trace(4), trace(5));
}

TEST(NavigationModelTest, TheNewProcessesAreOffByDefault) {
  // Default keys: no delay, no glitch, no baro drift, no attitude bias; the mocap estimate is its
  // white noise only, held between outputs.
  const StateEstimateConfig c;
  EXPECT_EQ(c.delay_s, 0.0);
  EXPECT_EQ(c.glitch_rate_per_min, 0.0);
  EXPECT_EQ(c.baro_drift_m, 0.0);
  EXPECT_EQ(c.attitude_bias_deg, 0.0);
  EXPECT_EQ(c.yaw_bias_deg, 0.0);
  NavigationModel nav(c, 9);
  QuadTruth x;
  nav.step(0, x, true);
  const Eigen::Vector3d e0 = nav.estimate().position_w;
  EXPECT_GT(e0.norm(), 0);
  EXPECT_LT(e0.norm(), 5 * c.position_noise_m * std::sqrt(3.0));
  x.position_w.x() = 0.5;
  nav.step(0.0025, x, false);  // between outputs: the same error on the new truth
  EXPECT_NEAR((nav.estimate().position_w - x.position_w - e0).norm(), 0, 1e-12);
  EXPECT_TRUE(nav.attitudeBias().isZero());
  EXPECT_EQ(nav.glitchCount(), 0);
}
