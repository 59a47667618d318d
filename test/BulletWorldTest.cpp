#include <gtest/gtest.h>

#include <cmath>

#include "SimTestUtil.h"
#include "deckland_sim/world.h"

using namespace deckland::sim;
using deckland::Setpoint;

namespace {
const std::string& cfg() {
  static const std::string dir = test::makeConfigDir("bullet");
  return dir;
}
Scenario calmScenario(const std::string& extra = "") { return test::calmScenario(cfg(), extra); }
Setpoint at(const Eigen::Vector3d& p) {
  Setpoint sp;
  sp.position_w = p;
  return sp;
}
void run(World& w, const Setpoint& sp, double seconds) {
  const int n = static_cast<int>(std::round(seconds / w.dt()));
  for (int i = 0; i < n; ++i) w.step(sp);
}
double tiltDeg(const WorldTruth& x) {
  return std::acos(std::clamp(x.quad.q_wb.toRotationMatrix()(2, 2), -1.0, 1.0)) * 180 / M_PI;
}
const Eigen::Vector2d kPadHalf(0.35, 0.35);
}  // namespace

TEST(BulletWorldTest, QuadRestsOnTheGroundAtTheStart) {
  const Scenario s = calmScenario();
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, kPadHalf);
  run(w, at(w.truth().quad.position_w), 2.0);
  EXPECT_NEAR(w.truth().quad.position_w.z(), QuadGeometry::kGearDepth_m, 0.02);
  EXPECT_TRUE(w.contacts().on_ground_now);
  EXPECT_FALSE(w.contacts().hit_sea);  // not lifted off yet: the ground is where it started
}

TEST(BulletWorldTest, AltitudeStepResponse) {
  const Scenario s = calmScenario();
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, kPadHalf);
  const Eigen::Vector3d target(-6, 4, 3);
  double zmax = 0, t90 = -1;
  while (w.time() < 10) {
    w.step(at(target));
    const double z = w.truth().quad.position_w.z();
    zmax = std::max(zmax, z);
    if (t90 < 0 && z > 0.12 + 0.9 * (3 - 0.12)) t90 = w.time();
  }
  const WorldTruth x = w.truth();
  EXPECT_NEAR(x.quad.position_w.z(), 3.0, 0.03);
  EXPECT_LT((x.quad.position_w.head<2>() - target.head<2>()).norm(), 0.03);
  EXPECT_LT(zmax, 3.3);  // overshoot under 10 % of the step
  EXPECT_GT(t90, 0.5);   // limited by the climb rate (3 m/s) ...
  EXPECT_LT(t90, 4.0);   // ... but gets there
}

TEST(BulletWorldTest, HorizontalStepResponseRespectsTheTiltLimit) {
  const Scenario s = calmScenario();
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, kPadHalf);
  run(w, at({-6, 4, 3}), 8.0);
  const Eigen::Vector3d target(-2, 4, 3);
  double xmax = -10, tilt_max = 0, vmax = 0;
  while (w.time() < 20) {
    w.step(at(target));
    const WorldTruth x = w.truth();
    xmax = std::max(xmax, x.quad.position_w.x());
    tilt_max = std::max(tilt_max, tiltDeg(x));
    vmax = std::max(vmax, x.quad.velocity_w.head<2>().norm());
  }
  const WorldTruth x = w.truth();
  EXPECT_LT((x.quad.position_w - target).norm(), 0.05);
  EXPECT_LT(xmax - target.x(), 0.4);
  EXPECT_LE(tilt_max, s.quad.max_tilt_deg + 3.0);
  EXPECT_LE(vmax, s.quad.max_speed_mps + 0.3);
  EXPECT_GT(vmax, 1.0);
}

TEST(BulletWorldTest, VelocityFeedForwardTracksAMovingSetpoint) {
  const Scenario s = calmScenario();
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, kPadHalf);
  run(w, at({-6, 4, 3}), 8.0);
  Setpoint sp;
  sp.has_velocity_ff = true;
  sp.velocity_ff_w = Eigen::Vector3d(1.0, 0, 0);
  const double t0 = w.time();
  while (w.time() < t0 + 10) {
    sp.position_w = Eigen::Vector3d(-6 + 1.0 * (w.time() - t0), 4, 3);
    w.step(sp);
  }
  EXPECT_LT((w.truth().quad.position_w - sp.position_w).norm(), 0.1);
  EXPECT_NEAR(w.truth().quad.velocity_w.x(), 1.0, 0.1);
}

TEST(BulletWorldTest, MotorLagDelaysTheThrust) {
  const Scenario s = calmScenario();
  Autopilot ap(s.quad, QuadGeometry::inertia());
  ap.arm();
  QuadTruth x;
  const Wrench u = ap.step(at({0, 0, 5}), x, 0.0025);
  EXPECT_GT(ap.commandedThrust(), s.quad.mass_kg * 9.81);
  EXPECT_LT(u.thrust_n, 0.2 * ap.commandedThrust());
  EXPECT_LE(ap.commandedThrust(), s.quad.max_thrust_n);
  Setpoint cut = at({0, 0, 5});
  cut.motor_cut = true;
  EXPECT_EQ(ap.step(cut, x, 0.0025).thrust_n, 0.0);
  EXPECT_EQ(ap.step(at({0, 0, 5}), x, 0.0025).thrust_n, 0.0);  // a cut is final
}

TEST(BulletWorldTest, GentleLandingOnAMovingDeckIsDetectedAndTheQuadRidesAlong) {
  const Scenario s = calmScenario("vessel: {speed_mps: 1.0}\n");
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, kPadHalf);
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.translation() = Eigen::Vector3d(0, 0, 1.5);
  w.placeQuad(wMb, Eigen::Vector3d(1.0, 0, 0));
  Setpoint sp;
  sp.has_velocity_ff = true;
  bool cut = false;
  while (w.time() < 12) {
    const DeckState d = sea.at(w.time());
    const double h = 0.5 + QuadGeometry::kGearDepth_m + std::max(0.0, 1.0 - 0.3 * w.time());
    sp.position_w = Eigen::Vector3d(d.wMd.translation().x(), d.wMd.translation().y(), h - 0.1);
    sp.velocity_ff_w = Eigen::Vector3d(1.0, 0, 0);
    if (w.contacts().touched_deck) cut = true;
    sp.motor_cut = cut;
    w.step(sp);
  }
  const ContactReport& c = w.contacts();
  ASSERT_TRUE(c.touched_deck);
  EXPECT_LT(std::abs(c.touchdown_rel_vz_mps), 0.6);
  EXPECT_LT(c.touchdown_error_m, 0.1);
  EXPECT_FALSE(c.touchdown_off_pad);
  EXPECT_FALSE(c.hard_contact);
  EXPECT_FALSE(c.tipped);
  EXPECT_LT(c.first_problem_time_s, 0);
  EXPECT_TRUE(c.on_deck_now);
  EXPECT_TRUE(w.autopilot().motorsCut());
  // Resting on the deck, carried by it.
  const WorldTruth x = w.truth();
  EXPECT_NEAR(x.quad.velocity_w.x(), 1.0, 0.05);
  EXPECT_NEAR((x.deck.wMd.inverse() * x.quad.position_w).z(), QuadGeometry::kGearDepth_m, 0.02);
}

TEST(BulletWorldTest, FreeFallGivesAFastTouchdown) {
  const Scenario s = calmScenario("quad: {drag_coeff: 0.0}\n");
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, kPadHalf);
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.translation() = Eigen::Vector3d(0, 0, 0.5 + 2.0);
  w.placeQuad(wMb, Eigen::Vector3d::Zero());
  Setpoint sp = at(wMb.translation());
  sp.motor_cut = true;
  run(w, sp, 2.0);
  ASSERT_TRUE(w.contacts().touched_deck);
  // Fall of 2.0 - 0.12 m: v = sqrt(2 g h) = 6.07 m/s.
  EXPECT_NEAR(w.contacts().touchdown_rel_vz_mps, -std::sqrt(2 * 9.81 * 1.88), 0.15);
  EXPECT_TRUE(w.contacts().motors_cut_at_touchdown);
}

TEST(BulletWorldTest, TouchdownOffThePadIsFlagged) {
  const Scenario s = calmScenario();
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, kPadHalf);
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.translation() = Eigen::Vector3d(1.2, 0.3, 0.5 + 0.3);
  w.placeQuad(wMb, Eigen::Vector3d::Zero());
  Setpoint sp = at(wMb.translation());
  sp.motor_cut = true;
  run(w, sp, 1.0);
  ASSERT_TRUE(w.contacts().touched_deck);
  EXPECT_TRUE(w.contacts().touchdown_off_pad);
  EXPECT_NEAR(w.contacts().touchdown_error_m, std::hypot(1.2, 0.3), 0.02);
  EXPECT_GE(w.contacts().first_problem_time_s, 0);
}

TEST(BulletWorldTest, TippingOverIsACrash) {
  const Scenario s = calmScenario();
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, kPadHalf);
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.linear() = Eigen::AngleAxisd(75 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  wMb.translation() = Eigen::Vector3d(0, 0, 0.5 + 0.4);
  w.placeQuad(wMb, Eigen::Vector3d::Zero());
  Setpoint sp = at(wMb.translation());
  sp.motor_cut = true;
  run(w, sp, 1.5);
  ASSERT_TRUE(w.contacts().touched_deck);
  EXPECT_TRUE(w.contacts().hard_contact || w.contacts().tipped);
  EXPECT_GE(w.contacts().first_problem_time_s, 0);
}

TEST(BulletWorldTest, FallingIntoTheSeaIsACrash) {
  const Scenario s = calmScenario();
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, kPadHalf);
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.translation() = Eigen::Vector3d(-6, 4, 2.0);
  w.placeQuad(wMb, Eigen::Vector3d::Zero());
  Setpoint sp = at(wMb.translation());
  sp.motor_cut = true;
  run(w, sp, 1.5);
  EXPECT_FALSE(w.contacts().touched_deck);
  EXPECT_TRUE(w.contacts().hit_sea);
  EXPECT_GE(w.contacts().first_problem_time_s, 0);
}

TEST(BulletWorldTest, DrydenTurbulenceIsInTheWindTheQuadFeels) {
  // Off (the default): the wind is the steady one, exactly.
  const Scenario off = calmScenario("faults: {wind_mps: [3, 0]}\n");
  SeaMotion sea(off.sea, off.vessel, off.time_limit_s, off.seed);
  World steady(off, sea, kPadHalf);
  run(steady, at(Eigen::Vector3d(-6, 4, 3)), 2.0);
  EXPECT_EQ(steady.wind(), Eigen::Vector3d(3, 0, 0));
  // On: the wind of the same scenario plus the turbulence of W20 = 8 m/s at the quad's height
  // (3 m, under 10 ft: sigma_w = 0.8 m/s), which pushes the hovering quad about.
  const Scenario on =
      calmScenario("faults: {wind_mps: [3, 0]}\nturbulence: {model: dryden, wind_20ft_mps: 8}\n");
  World w(on, sea, kPadHalf);
  const Eigen::Vector3d hover(-6, 4, 3);
  run(w, at(hover), 8.0);
  double sum_z = 0, sum_zz = 0, max_off = 0;
  const int n = static_cast<int>(std::round(60.0 / w.dt()));  // about 60 T_w = L_w / V
  for (int i = 0; i < n; ++i) {
    w.step(at(hover));
    const double z = w.wind().z();
    sum_z += z;
    sum_zz += z * z;
    max_off = std::max(max_off, (w.truth().quad.position_w - hover).norm());
  }
  const double mean_z = sum_z / n, std_z = std::sqrt(sum_zz / n - mean_z * mean_z);
  EXPECT_GT(std_z, 0.5);
  EXPECT_LT(std_z, 1.2);
  EXPECT_GT(max_off, 0.02);
  // The same seed, the same wind.
  World again(on, sea, kPadHalf);
  run(again, at(hover), 8.0);
  World first(on, sea, kPadHalf);
  run(first, at(hover), 8.0);
  EXPECT_EQ(again.wind(), first.wind());
}
