#include <gtest/gtest.h>

#include <cmath>

#include "SimTestUtil.h"
#include "deckland_sim/sensors.h"
#include "deckland_sim/world.h"

using namespace deckland::sim;

namespace {
// A plane through (0, 0, zp) tilted by tilt_deg about y: the distance along the ray (negative
// beyond the ray's end or from behind) and its normal.
Rangefinder::RayCast plane(double zp, double tilt_deg = 0) {
  const Eigen::Vector3d n =
      Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ();
  return [zp, n](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    RayHit h;
    h.normal_w = n;
    const double along = n.dot(b - a);
    if (along >= 0) return h;
    const double f = n.dot(Eigen::Vector3d(0, 0, zp) - a) / along;
    if (f >= 0 && f <= 1) h.distance_m = f * (b - a).norm();
    return h;
  };
}
// A deck edge: the deck's top at 0.5 m for x < 0, the sea at 0 m beyond.
Rangefinder::RayCast edge() {
  const Rangefinder::RayCast deck = plane(0.5), sea = plane(0.0);
  return [deck, sea](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const RayHit d = deck(a, b);
    if (d.distance_m >= 0 && (a + (b - a).normalized() * d.distance_m).x() < 0) return d;
    return sea(a, b);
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

TEST(RangefinderTest, ADeckTiltedBeyondTheIncidenceLimitSendsNoEcho) {
  RangefinderConfig c;
  c.position_b = Eigen::Vector3d(0, 0, -0.05);
  c.noise_m = 0;
  // A 15 deg cone over a deck tilted 20 deg: the nearest-to-normal ray meets it 12.5 deg off.
  EXPECT_LT(Rangefinder(c, 1).measure(0, bodyAt(2.05), plane(0, 20)).range_m, c.max_m);
  c.max_incidence_deg = 10;
  Rangefinder specular(c, 1);
  EXPECT_EQ(specular.measure(0, bodyAt(2.05), plane(0, 20)).range_m, c.max_m);
  EXPECT_GT(specular.trueRange(bodyAt(2.05), plane(0, 20)), 0.0);  // the geometry is still there
  // Tilted 5 deg, a ray of the cone meets it square: an echo.
  EXPECT_NEAR(specular.measure(0, bodyAt(2.05), plane(0, 5)).range_m, 2.0, 0.01);
}

TEST(RangefinderTest, ThePingCycleLimitsTheRate) {
  RangefinderConfig c;
  c.ping_period_s = 0.06;
  Rangefinder r(c, 1);
  int readings = 0;
  for (int k = 0; k < 30; ++k) {  // 30 Hz ticks for one second
    if (const auto reading = r.ping(k / 30.0, bodyAt(2.0), plane(0))) {
      ++readings;
      EXPECT_DOUBLE_EQ(reading->stamp_s, k / 30.0);
    }
  }
  EXPECT_EQ(readings, 15);  // every other tick: 1/30 s < 0.06 s <= 2/30 s
  c.ping_period_s = 0;
  Rangefinder every(c, 1);
  for (int k = 0; k < 30; ++k) EXPECT_TRUE(every.ping(k / 30.0, bodyAt(2.0), plane(0)));
}

TEST(RangefinderTest, WithTimeOfFlightTheReadingIsTheRangeWhenThePingMetTheDeck) {
  RangefinderConfig c;
  c.position_b = Eigen::Vector3d(0, 0, -0.05);
  c.noise_m = 0;
  c.cone_deg = 0;
  c.time_of_flight = true;
  Rangefinder r(c, 1);
  const double c_mps = speedOfSoundMps(20.0);
  double reading = 0.0, d = 0.0;
  for (int k = 0; k < 10; ++k) {  // descending at 1 m/s
    const double t = k / 30.0;
    d = 2.0 - t;
    reading = r.measure(t, bodyAt(d + 0.05), plane(0)).range_m;
  }
  // d / c earlier the range was longer by 1 m/s times that.
  EXPECT_NEAR(reading, d + d / c_mps, 1e-9);
  EXPECT_GT(reading - d, 0.004);
}

TEST(RangefinderTest, MultipathAtADeckEdgeReadsTheFarthestEcho) {
  RangefinderConfig c;
  c.position_b = Eigen::Vector3d(0, 0, -0.05);
  c.noise_m = 0;
  c.multipath_prob = 1.0;
  // The sensor 1.5 m above the deck, 0.1 m inside its edge: the outer rays reach the sea 2 m down.
  Eigen::Isometry3d over_edge = bodyAt(2.05);
  over_edge.translation().x() = -0.1;
  Rangefinder r(c, 1);
  EXPECT_NEAR(r.measure(0, over_edge, edge()).range_m, 2.0, 0.02);
  // Over the deck's middle every ray echoes alike: the nearest.
  Eigen::Isometry3d over_deck = over_edge;
  over_deck.translation().x() = -1.0;
  EXPECT_NEAR(r.measure(0, over_deck, edge()).range_m, 1.5, 1e-6);
  c.multipath_prob = 0.0;
  EXPECT_NEAR(Rangefinder(c, 1).measure(0, over_edge, edge()).range_m, 1.5, 1e-6);
}

TEST(RangefinderTest, AWarmerAirReadsShortAndEachRunDrawsItsAir) {
  RangefinderConfig c;
  c.position_b = Eigen::Vector3d(0, 0, -0.05);
  c.noise_m = 0;
  c.air_temperature_c = 35;
  Rangefinder warm(c, 1);
  EXPECT_DOUBLE_EQ(warm.airTemperatureC(), 35.0);
  EXPECT_NEAR(warm.scale(), speedOfSoundMps(20) / speedOfSoundMps(35), 1e-12);
  EXPECT_LT(warm.scale(), 0.98);
  EXPECT_NEAR(warm.measure(0, bodyAt(2.05), plane(0)).range_m, 2.0 * warm.scale(), 1e-9);
  // Drawn per run around air_temperature_c, from a stream of its own: the readings' noise stays
  // that of a run at a fixed temperature.
  c.air_temperature_c = 20;
  c.air_temperature_std_c = 8;
  c.noise_m = 0.01;
  double sum = 0, sum2 = 0;
  const int runs = 2000;
  for (int seed = 1; seed <= runs; ++seed) {
    const double t_c = Rangefinder(c, seed).airTemperatureC();
    sum += t_c - 20;
    sum2 += (t_c - 20) * (t_c - 20);
  }
  EXPECT_NEAR(sum / runs, 0.0, 0.6);
  EXPECT_NEAR(std::sqrt(sum2 / runs), 8.0, 0.5);
  RangefinderConfig fixed = c;
  fixed.air_temperature_std_c = 0;
  Rangefinder drawn(c, 7), still(fixed, 7);
  ASSERT_NE(drawn.scale(), 1.0);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(drawn.measure(k, bodyAt(2.05), plane(0)).range_m - 2.0 * drawn.scale(),
                still.measure(k, bodyAt(2.05), plane(0)).range_m - 2.0, 1e-9);
  }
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
  auto cast = [&w](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return w.rayHit(a, b); };
  EXPECT_NEAR(r.measure(0, bodyAt(2.05), cast).range_m, 1.5, 1e-3);  // deck top at 0.5 m
  Eigen::Isometry3d sea_side = bodyAt(2.05);
  sea_side.translation().x() = 10;
  EXPECT_NEAR(r.measure(0, sea_side, cast).range_m, 2.0, 1e-3);
  // The deck's top faces up.
  const RayHit deck_top = w.rayHit(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(0, 0, -1));
  ASSERT_GT(deck_top.distance_m, 0.0);
  EXPECT_GT(deck_top.normal_w.z(), 0.999);
  // The quad itself is never seen by its own sensor.
  EXPECT_NEAR(r.measure(0, Eigen::Isometry3d(Eigen::Translation3d(w.truth().quad.position_w)), cast)
                  .range_m,
              w.truth().quad.position_w.z() - 0.05, 1e-3);
}
