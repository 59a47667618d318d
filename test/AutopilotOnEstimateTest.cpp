// The autopilot model controls on its navigation estimate while the physics stays on truth: a
// biased position estimate moves the real vehicle off the setpoint by that bias, an attitude
// error tilts it until the position loop has learnt it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "SimTestUtil.h"
#include "deckland_sim/navigation.h"
#include "deckland_sim/world.h"

using namespace deckland::sim;
using deckland::Setpoint;

namespace {
const std::string& cfg() {
  static const std::string dir = test::makeConfigDir("on_estimate");
  return dir;
}
Scenario calmScenario(const std::string& extra = "") { return test::calmScenario(cfg(), extra); }
const Eigen::Vector2d kPadHalf(0.35, 0.35);
const Eigen::Vector3d kHover(-6, 4, 3);
double tiltDeg(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp(q.toRotationMatrix()(2, 2), -1.0, 1.0)) * 180 / M_PI;
}
Setpoint at(const Eigen::Vector3d& p) {
  Setpoint sp;
  sp.position_w = p;
  return sp;
}
}  // namespace

TEST(AutopilotOnEstimateTest, AConstantPositionBiasMovesTheVehicleOffBySameAmount) {
  const Scenario s = calmScenario();
  const Eigen::Vector3d bias(0.4, -0.3, 0.2);
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World on_truth(s, sea, kPadHalf), on_estimate(s, sea, kPadHalf);
  while (on_truth.time() < 15) {
    on_truth.step(at(kHover));
    QuadState est = on_estimate.truth().quad;
    est.position_w += bias;
    on_estimate.step(at(kHover), est);
  }
  EXPECT_LT((on_truth.truth().quad.position_w - kHover).norm(), 0.03);
  const Eigen::Vector3d p = on_estimate.truth().quad.position_w;
  EXPECT_LT((p - (kHover - bias)).norm(), 0.03) << p.transpose();
}

TEST(AutopilotOnEstimateTest, TheNavigationModelsBiasReachesTheVehicle) {
  // A GPS-like bias that barely wanders (tau 1e5 s), no white noise: the vehicle ends off the
  // setpoint by the estimate's error, and its estimate on the setpoint.
  const Scenario s = calmScenario(
      "state_estimate: {model: gps, position_noise_m: 0.0, velocity_noise_mps: 0.0, "
      "attitude_noise_deg: 0.0, bias_m: 0.5, bias_tau_s: 100000}\n");
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, kPadHalf);
  NavigationModel nav(s.state_estimate, 3);
  long k = 0;
  while (w.time() < 15) {
    nav.step(w.time(), w.truth().quad, k++ % 8 == 0);
    w.step(at(kHover), nav.estimate());
  }
  const Eigen::Vector3d err = nav.positionError();
  EXPECT_GT(err.norm(), 0.1);  // this seed's bias is not small
  EXPECT_LT((nav.estimate().position_w - kHover).norm(), 0.03);
  EXPECT_LT((w.truth().quad.position_w - (kHover - err)).norm(), 0.03);
}

TEST(AutopilotOnEstimateTest, AnAttitudeErrorTiltsTheVehicleUntilThePositionLoopLearnsIt) {
  const Scenario s = calmScenario();
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, kPadHalf);
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.translation() = kHover;
  w.placeQuad(wMb, Eigen::Vector3d::Zero());
  const double bias_deg = 2.0;
  const Eigen::Quaterniond q_bias(
      Eigen::AngleAxisd(bias_deg * M_PI / 180, Eigen::Vector3d::UnitX()));
  double max_tilt_early = 0, max_off = 0;
  while (w.time() < 30) {
    QuadState est = w.truth().quad;
    est.q_wb = q_bias * est.q_wb;
    w.step(at(kHover), est);
    const WorldTruth x = w.truth();
    if (w.time() < 2) max_tilt_early = std::max(max_tilt_early, tiltDeg(x.quad.q_wb));
    max_off = std::max(max_off, (x.quad.position_w - kHover).head<2>().norm());
  }
  // The autopilot levels what it believes is its attitude: the true vehicle tilts by the error
  // and drifts sideways, until the velocity loop's integrator holds the believed tilt.
  EXPECT_GT(max_tilt_early, 0.7 * bias_deg);
  EXPECT_LT(max_tilt_early, 2.0 * bias_deg);
  EXPECT_GT(max_off, 0.05);
  const WorldTruth x = w.truth();
  EXPECT_LT((x.quad.position_w - kHover).norm(), 0.03);
  EXPECT_LT(tiltDeg(x.quad.q_wb), 0.3);  // level in truth, tilted by the error in its estimate
  EXPECT_NEAR(tiltDeg(q_bias * x.quad.q_wb), bias_deg, 0.3);
}
