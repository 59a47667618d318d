#include <gtest/gtest.h>

#include <cmath>

#include "SimTestUtil.h"
#include "deckland_sim/sensors.h"
#include "deckland_sim/world.h"

using namespace deckland::sim;

namespace {
// A horizontal plane at height zp: the distance along the ray, or -1 beyond the ray's end.
Rangefinder::RayCast plane(double zp) {
  return [zp](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double dz = b.z() - a.z();
    if (dz >= 0) return -1.0;
    const double f = (zp - a.z()) / dz;
    if (f < 0 || f > 1) return -1.0;
    return f * (b - a).norm();
  };
}
Eigen::Isometry3d bodyAt(double z, double tilt_deg = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0, 0, z);
  return T;
}
}  // namespace

TEST(RangefinderTest, NoiseHasTheConfiguredStatistics) {
  RangefinderConfig c;
  c.position_b = Eigen::Vector3d(0, 0, -0.05);  // the geometry these expectations are written for
  c.noise_m = 0.01;
  Rangefinder r(c, 42);
  const double h = 1.55;  // sensor 5 cm under base_link: 1.5 m
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x = r.measure(i * 0.033, bodyAt(h), plane(0)).range_m - 1.5;
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.0005);
  EXPECT_NEAR(sd, 0.01, 0.0005);
}

TEST(RangefinderTest, TheNearestEchoInTheConeWins) {
  RangefinderConfig c;
  c.position_b = Eigen::Vector3d(0, 0, -0.05);  // the geometry these expectations are written for
  c.noise_m = 0;
  Rangefinder r(c, 1);
  // Tilted 5 deg: a ray of the 15 deg cone is nearer to the vertical than the axis.
  const double d = r.trueRange(bodyAt(2.05, 5.0), plane(0));
  EXPECT_LT(d, 2.0 / std::cos(5 * M_PI / 180) - 1e-4);
  EXPECT_GE(d, 2.0 - 1e-9);
  EXPECT_LT(d, 2.0 / std::cos(2.6 * M_PI / 180));
  // With no cone only the axis counts.
  c.cone_deg = 0;
  Rangefinder axis(c, 1);
  EXPECT_NEAR(axis.trueRange(bodyAt(2.05, 5.0), plane(0)),
              (2.05 - 0.05 * std::cos(5 * M_PI / 180)) / std::cos(5 * M_PI / 180), 1e-6);
}

TEST(RangefinderTest, NoEchoReadsMaxOrZero) {
  RangefinderConfig c;
  c.position_b = Eigen::Vector3d(0, 0, -0.05);  // the geometry these expectations are written for
  Rangefinder r(c, 3);
  EXPECT_EQ(r.measure(0, bodyAt(10), plane(0)).range_m, c.max_m);
  c.no_echo = "zero";
  Rangefinder z(c, 3);
  EXPECT_EQ(z.measure(0, bodyAt(10), plane(0)).range_m, 0.0);
  // Too near: the blind zone reads the minimum.
  EXPECT_EQ(z.measure(0, bodyAt(0.055), plane(0)).range_m, c.min_m);
}

TEST(RangefinderTest, DropoutsAndSpikesHappenAtTheirRates) {
  RangefinderConfig c;
  c.position_b = Eigen::Vector3d(0, 0, -0.05);  // the geometry these expectations are written for
  c.noise_m = 0.005;
  c.dropout_prob = 0.2;
  c.spike_prob = 0.1;
  Rangefinder r(c, 11);
  const int n = 20000;
  int dropped = 0, spiked = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.measure(i, bodyAt(1.05), plane(0)).range_m;
    if (x == c.max_m)
      ++dropped;
    else if (std::abs(x - 1.0) > 0.05)
      ++spiked;
  }
  // Spikes come only from the readings that were not dropped; a spike within 5 cm goes unseen.
  const double p_spike_seen = 0.8 * 0.1 * (1 - 0.1 / (c.max_m - c.min_m));
  EXPECT_NEAR(dropped / double(n), 0.2, 0.01);
  EXPECT_NEAR(spiked / double(n), p_spike_seen, 0.008);
}

TEST(RangefinderTest, BulletRaysSeeTheDeckAndTheSea) {
  const std::string cfg = test::makeConfigDir("rangefinder");
  const Scenario s = test::scenarioFromText(
      "sea: {heave_peak_to_peak_m: 0.0, roll_amplitude_deg: 0.0, pitch_amplitude_deg: 0.0}\n", cfg);
  SeaMotion sea(s.sea, s.vessel, s.time_limit_s, s.seed);
  World w(s, sea, {0.35, 0.35});
  w.step(deckland::Setpoint{});
  RangefinderConfig c;
  c.position_b = Eigen::Vector3d(0, 0, -0.05);  // the geometry these expectations are written for
  c.noise_m = 0;
  Rangefinder r(c, 1);
  auto cast = [&w](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return w.rayDistance(a, b);
  };
  EXPECT_NEAR(r.measure(0, bodyAt(2.05), cast).range_m, 1.5, 1e-3);  // deck top at 0.5 m
  Eigen::Isometry3d sea_side = bodyAt(2.05);
  sea_side.translation().x() = 10;
  EXPECT_NEAR(r.measure(0, sea_side, cast).range_m, 2.0, 1e-3);
  // The quad itself is never seen by its own sensor.
  EXPECT_NEAR(r.measure(0, Eigen::Isometry3d(Eigen::Translation3d(w.truth().quad.position_w)), cast)
                  .range_m,
              w.truth().quad.position_w.z() - 0.05, 1e-3);
}
