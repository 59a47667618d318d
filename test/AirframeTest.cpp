// The airframe of a run against the autopilot's nominal one: mass, thrust and drag drawn per
// run, the battery's sag, ground effect, and the Bullet world moving the body with them.
#include <gtest/gtest.h>

#include <cmath>

#include "SimTestUtil.h"
#include "deckland_sim/airframe.h"
#include "deckland_sim/world.h"

using namespace deckland::sim;

TEST(Airframe, IsTheNominalOneWithoutVariation) {
  QuadConfig q;
  const Airframe a = drawAirframe(q, 3);
  EXPECT_DOUBLE_EQ(a.mass_kg, q.mass_kg);
  EXPECT_DOUBLE_EQ(a.thrust_scale, 1.0);
  EXPECT_DOUBLE_EQ(a.drag_coeff, q.drag_coeff);
}

TEST(Airframe, EachRunDrawsItsOwnWithinTheGivenSpread) {
  QuadConfig q;
  q.mass_std_frac = 0.05;
  q.thrust_std_frac = 0.08;
  q.drag_std_frac = 0.2;
  double m = 0, m2 = 0, t = 0, t2 = 0, d = 0, d2 = 0;
  const int runs = 4000;
  for (int seed = 1; seed <= runs; ++seed) {
    const Airframe a = drawAirframe(q, seed);
    const double fm = a.mass_kg / q.mass_kg - 1, fd = a.drag_coeff / q.drag_coeff - 1;
    const double ft = a.thrust_scale - 1;
    m += fm, m2 += fm * fm, t += ft, t2 += ft * ft, d += fd, d2 += fd * fd;
  }
  EXPECT_NEAR(m / runs, 0.0, 0.004);
  EXPECT_NEAR(std::sqrt(m2 / runs), 0.05, 0.003);
  EXPECT_NEAR(std::sqrt(t2 / runs), 0.08, 0.004);
  EXPECT_NEAR(std::sqrt(d2 / runs), 0.2, 0.01);
  EXPECT_NEAR(t / runs, 0.0, 0.006);
  EXPECT_NEAR(d / runs, 0.0, 0.015);
  // The same seed, the same airframe; another, another.
  EXPECT_DOUBLE_EQ(drawAirframe(q, 9).mass_kg, drawAirframe(q, 9).mass_kg);
  EXPECT_NE(drawAirframe(q, 9).mass_kg, drawAirframe(q, 10).mass_kg);
}

TEST(Airframe, TheBatterySagsLinearlyToItsFloor) {
  QuadConfig q;
  EXPECT_DOUBLE_EQ(batteryThrustFactor(q, 500.0), 1.0);
  q.battery_sag_frac = 0.2;
  q.battery_full_s = 600;
  EXPECT_DOUBLE_EQ(batteryThrustFactor(q, 0.0), 1.0);
  EXPECT_NEAR(batteryThrustFactor(q, 300.0), 0.9, 1e-12);
  EXPECT_NEAR(batteryThrustFactor(q, 6000.0), 0.8, 1e-12);
}

TEST(Airframe, GroundEffectGrowsAsTheRotorsNearTheSurface) {
  const double R = 0.12;
  EXPECT_DOUBLE_EQ(groundEffectFactor(0.3, 0.0), 1.0);                     // off
  EXPECT_NEAR(groundEffectFactor(R, R), 1.0 / (1.0 - 1.0 / 16.0), 1e-12);  // z = R: +6.7 %
  EXPECT_LT(groundEffectFactor(10 * R, R), 1.001);
  EXPECT_GT(groundEffectFactor(0.5 * R, R), groundEffectFactor(R, R));
  EXPECT_DOUBLE_EQ(groundEffectFactor(0.01, R), kMaxGroundEffect);
  EXPECT_DOUBLE_EQ(groundEffectFactor(0.0, R), kMaxGroundEffect);
}

namespace {
// The quad's height after `seconds` hovering at a setpoint 2 m above its start, in a still world.
double hoverHeight(const std::string& quad_keys, double seconds) {
  const Scenario s =
      test::calmScenario(test::makeConfigDir("airframe"), "quad: {" + quad_keys + "}\n");
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, {0.35, 0.35});
  deckland::Setpoint sp;
  sp.position_w = s.quad.start + Eigen::Vector3d(0, 0, 2.0 + QuadGeometry::kGearDepth_m);
  const int steps = static_cast<int>(seconds * s.physics_rate_hz);
  for (int k = 0; k < steps; ++k) w.step(sp);
  return w.truth().quad.position_w.z() - sp.position_w.z();
}
}  // namespace

TEST(Airframe, TheWorldFliesTheTrueAirframeAndTheAutopilotsIntegratorAbsorbsIt) {
  // An airframe other than the one the autopilot believes climbs otherwise at first...
  const double nominal = hoverHeight("", 2.0);
  const double other = hoverHeight("thrust_std_frac: 0.1, mass_std_frac: 0.1", 2.0);
  EXPECT_GT(std::abs(other - nominal), 0.005);
  // ...and the velocity loop's integrator brings it back.
  EXPECT_NEAR(hoverHeight("thrust_std_frac: 0.1, mass_std_frac: 0.1", 20.0), 0.0, 0.03);
  // A battery drained to 85 % of its thrust over 10 s, held by the integrator too once drained.
  EXPECT_NEAR(hoverHeight("battery_sag_frac: 0.15, battery_full_s: 10", 25.0), 0.0, 0.03);
  // Drained to 60 %, more than the velocity integrator's authority (3 m/s^2): it sinks.
  EXPECT_LT(hoverHeight("battery_sag_frac: 0.4, battery_full_s: 10", 25.0), -0.1);
}
