// The touchdown evidence (accelerometer spike, thrust fall) and its verdict with the range.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "deckland/guidance/params.h"
#include "deckland/input_error.h"
#include "deckland/estimation/touchdown_detector.h"

using deckland::TouchdownDetector;
using deckland::TouchdownDetectorConfig;
using deckland::TouchdownEvidence;
using deckland::TouchdownVerdict;
using Eigen::Vector3d;

namespace {

constexpr double kImuDt = 0.005;    // 200 Hz
constexpr double kThrustDt = 0.02;  // 50 Hz

// Feeds hover-like samples (noise seeded) from t0 to t1: specific force (0, 0, g) + noise, thrust
// ratio `ratio`; a spike of `spike` m/s^2 added to body z in the sample at spike_at (if >= 0).
void feed(TouchdownDetector& d, double t0, double t1, double ratio, double spike_at = -1,
          double spike = 0.0, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 0.2);
  for (double t = t0; t < t1 - 1e-9; t += kImuDt) {
    Vector3d f(n(rng), n(rng), 9.81 + n(rng));
    if (spike_at >= 0 && std::abs(t - spike_at) < 0.5 * kImuDt) f.z() += spike;
    ASSERT_TRUE(d.addImu(t, f));
  }
  for (double t = t0; t < t1 - 1e-9; t += kThrustDt) ASSERT_TRUE(d.addThrust(t, ratio));
}

}  // namespace

TEST(TouchdownDetector, SpikeAndThrustDropIsContact) {
  TouchdownDetectorConfig c;
  TouchdownDetector d(c);
  feed(d, 0.0, 2.0, 1.0);
  TouchdownEvidence e = d.evidence(2.0);
  EXPECT_TRUE(e.available());
  EXPECT_FALSE(e.spike);
  EXPECT_TRUE(std::isnan(e.last_spike_s));
  EXPECT_FALSE(e.thrust_low);
  EXPECT_FALSE(e.contact());
  EXPECT_NEAR(e.thrust_ratio, 1.0, 1e-9);
  EXPECT_EQ(touchdownVerdict(e, true, 0.05, c), TouchdownVerdict::kNoContact);
  // Contact: a 30 m/s^2 spike, then the thrust falls to 0.6 of hover (the deck takes the weight).
  feed(d, 2.0, 2.2, 1.0, 2.05, 30.0);
  feed(d, 2.2, 3.0, 0.6);
  e = d.evidence(3.0);
  EXPECT_TRUE(e.spike);
  EXPECT_GT(e.peak_spike_mps2, 25.0);
  EXPECT_NEAR(e.last_spike_s, 2.05, kImuDt);  // when: the state machine ignores it after a lift-off
  EXPECT_TRUE(e.thrust_low);
  EXPECT_NEAR(e.thrust_ratio, 0.6, 1e-9);
  EXPECT_TRUE(e.contact());
  EXPECT_EQ(touchdownVerdict(e, true, 0.05, c), TouchdownVerdict::kContact);
  // Between the cut height and range_agree_m: the range agrees (a sonar on the deck reads about
  // its height above the feet), contact; above range_agree_m: disagreement.
  EXPECT_EQ(touchdownVerdict(e, true, 0.15, c), TouchdownVerdict::kContact);
  EXPECT_EQ(touchdownVerdict(e, true, c.range_agree_m + 0.01, c), TouchdownVerdict::kDisagreement);
  EXPECT_NE(e.describe().find("spike"), std::string::npos);
  EXPECT_NE(e.describe().find("0.60 of hover"), std::string::npos);
  // The spike is forgotten after spike_hold_s: no contact any more, though the thrust stays low.
  feed(d, 3.0, 2.05 + c.spike_hold_s + 0.2, 0.6);
  e = d.evidence(2.05 + c.spike_hold_s + 0.2);
  EXPECT_FALSE(e.spike);
  EXPECT_TRUE(e.thrust_low);
  EXPECT_FALSE(e.contact());
}

TEST(TouchdownDetector, EitherSignAloneIsNoContact) {
  TouchdownDetectorConfig c;
  TouchdownDetector spike_only(c), thrust_only(c);
  feed(spike_only, 0.0, 1.0, 1.0, 0.5, 30.0);  // a bump (gust, landing gear hit by spray)
  feed(thrust_only, 0.0, 1.0, 0.7);            // a descent that accelerates downwards
  for (const TouchdownDetector* d : {&spike_only, &thrust_only}) {
    const TouchdownEvidence e = d->evidence(1.0);
    EXPECT_TRUE(e.available());
    EXPECT_FALSE(e.contact());
    EXPECT_EQ(touchdownVerdict(e, true, 0.05, c), TouchdownVerdict::kNoContact);
  }
  EXPECT_TRUE(spike_only.evidence(1.0).spike);
  EXPECT_TRUE(thrust_only.evidence(1.0).thrust_low);
}

TEST(TouchdownDetector, RangeGlitchWithoutContactIsNoContactAndContactAgainstTheRangeDisagrees) {
  TouchdownDetectorConfig c;
  TouchdownDetector d(c);
  feed(d, 0.0, 1.0, 1.0);  // flying: the range says 0.03 m (a glitch), the rest says air
  const TouchdownEvidence air = d.evidence(1.0);
  EXPECT_EQ(touchdownVerdict(air, true, 0.03, c), TouchdownVerdict::kNoContact);
  EXPECT_NE(air.describe().find("no accelerometer spike"), std::string::npos);
  // On the deck while the range says 0.6 m (stuck, or an echo from below the deck): disagreement.
  feed(d, 1.0, 1.2, 1.0, 1.05, 30.0);
  feed(d, 1.2, 2.0, 0.5);
  const TouchdownEvidence deck = d.evidence(2.0);
  ASSERT_TRUE(deck.contact());
  EXPECT_EQ(touchdownVerdict(deck, true, 0.6, c), TouchdownVerdict::kDisagreement);
  EXPECT_EQ(touchdownVerdict(deck, false, 0.05, c), TouchdownVerdict::kDisagreement);
  EXPECT_EQ(touchdownVerdict(deck, true, std::nan(""), c), TouchdownVerdict::kDisagreement);
}

TEST(TouchdownDetector, NanOutOfOrderAndOutOfRangeSamplesRefused) {
  TouchdownDetector d;
  EXPECT_TRUE(d.addImu(1.0, Vector3d(0, 0, 9.81)));
  EXPECT_FALSE(d.addImu(1.1, Vector3d(0, std::nan(""), 9.81)));
  EXPECT_FALSE(d.addImu(1.1, Vector3d(0, 0, INFINITY)));
  EXPECT_FALSE(d.addImu(std::nan(""), Vector3d(0, 0, 9.81)));
  EXPECT_FALSE(d.addImu(0.9, Vector3d(0, 0, 40.0)));  // older than the last: a spike ignored
  EXPECT_TRUE(d.addThrust(1.0, 1.0));
  EXPECT_FALSE(d.addThrust(1.1, std::nan("")));
  EXPECT_FALSE(d.addThrust(1.1, -0.1));
  EXPECT_FALSE(d.addThrust(1.1, 11.0));
  EXPECT_FALSE(d.addThrust(0.9, 0.1));
  EXPECT_EQ(d.imuCount(), 1u);
  EXPECT_EQ(d.thrustCount(), 1u);
  const TouchdownEvidence e = d.evidence(1.0);
  EXPECT_TRUE(e.available());
  EXPECT_FALSE(e.spike);
  EXPECT_FALSE(e.thrust_low);
  EXPECT_FALSE(d.evidence(std::nan("")).available());
}

TEST(TouchdownDetector, StaleOrMissingIsUnavailableEvenWithContactSigns) {
  TouchdownDetectorConfig c;
  TouchdownDetector none(c);
  EXPECT_FALSE(none.evidence(5.0).imu_ok);
  EXPECT_FALSE(none.evidence(5.0).thrust_ok);
  EXPECT_EQ(touchdownVerdict(none.evidence(5.0), true, 0.05, c), TouchdownVerdict::kUnavailable);
  TouchdownDetector d(c);
  feed(d, 0.0, 1.0, 1.0, 0.9, 30.0);
  feed(d, 1.0, 1.5, 0.5);
  ASSERT_TRUE(d.evidence(1.5).contact());
  // The accelerometer stops (1.5 + max_imu_age_s later) while the thrust goes on.
  for (double t = 1.5; t < 1.5 + c.max_imu_age_s + 0.05; t += kThrustDt) d.addThrust(t, 0.5);
  const TouchdownEvidence e = d.evidence(1.5 + c.max_imu_age_s + 0.04);
  EXPECT_FALSE(e.imu_ok);
  EXPECT_FALSE(e.spike);
  EXPECT_TRUE(e.thrust_ok);
  EXPECT_FALSE(e.contact());
  EXPECT_EQ(touchdownVerdict(e, true, 0.05, c), TouchdownVerdict::kUnavailable);
  EXPECT_NE(e.describe().find("accelerometer missing or stale"), std::string::npos);
  // Samples after now are not used.
  TouchdownDetector later(c);
  feed(later, 2.0, 3.0, 0.5, 2.5, 30.0);
  EXPECT_FALSE(later.evidence(1.0).available());
}

TEST(TouchdownDetector, ConfigValidatedAndReadFromLandingYaml) {
  TouchdownDetectorConfig c;
  EXPECT_NO_THROW(c.validate());
  c.contact_thrust_ratio = 1.2;
  EXPECT_THROW(c.validate(), deckland::InputError);
  c = TouchdownDetectorConfig{};
  c.spike_mps2 = std::nan("");
  EXPECT_THROW(TouchdownDetector{c}, deckland::InputError);
  const deckland::LandingConfig lc = deckland::parseLandingConfig(
      "landing: {touchdown_confirmation: multi_sensor}\ntouchdown: {spike_mps2: 6.5, "
      "confirm_timeout_s: 3.0}\n");
  EXPECT_EQ(lc.landing.touchdown_confirmation, deckland::TouchdownConfirmation::kMultiSensor);
  const deckland::LandingConfig press =
      deckland::parseLandingConfig("touchdown: {press_speed_mps: 0.5, press_max_height_m: 0.12}\n");
  EXPECT_DOUBLE_EQ(press.touchdown.press_speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(press.touchdown.press_max_height_m, 0.12);
  for (const char* bad :
       {"touchdown: {press_speed_mps: 3}\n", "touchdown: {press_speed_mps: -0.1}\n",
        "touchdown: {press_max_height_m: 0.6}\n",
        "touchdown: {press_max_height_m: 0.2, range_agree_m: 0.18}\n"}) {
    try {
      deckland::parseLandingConfig(bad, "l.yaml");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const deckland::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("l.yaml:1: touchdown.press_"), std::string::npos)
          << e.what();
    }
  }
  // The press no faster than the cut's speed limit (a false spike's press meets the deck at it).
  try {
    deckland::parseLandingConfig(
        "landing: {max_touchdown_speed_mps: 0.4}\ntouchdown: {press_speed_mps: 0.5}\n", "l.yaml");
    ADD_FAILURE() << "a press faster than max_touchdown_speed_mps accepted";
  } catch (const deckland::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("touchdown.press_speed_mps: expected 0 (off) or a value "
                                         "up to landing.max_touchdown_speed_mps"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(deckland::parseLandingConfig(
      "landing: {max_touchdown_speed_mps: 0.4}\ntouchdown: {press_speed_mps: 0.4}\n"));
  EXPECT_EQ(deckland::parseLandingConfig("landing: {touchdown_confirmation: auto}\n")
                .landing.touchdown_confirmation,
            deckland::TouchdownConfirmation::kAuto);
  EXPECT_EQ(deckland::LandingConfig{}.landing.touchdown_confirmation,
            deckland::TouchdownConfirmation::kAuto);
  // `wired`: both sources seen at least once (what auto decides on), stale or not.
  TouchdownDetector w;
  EXPECT_FALSE(w.evidence(0.0).wired);
  ASSERT_TRUE(w.addImu(0.0, Eigen::Vector3d(0, 0, 9.81)));
  EXPECT_FALSE(w.evidence(0.0).wired);
  ASSERT_TRUE(w.addThrust(0.0, 1.0));
  EXPECT_TRUE(w.evidence(0.0).wired);
  EXPECT_TRUE(w.evidence(100.0).wired);
  EXPECT_FALSE(w.evidence(100.0).available());
  EXPECT_DOUBLE_EQ(lc.touchdown.spike_mps2, 6.5);
  EXPECT_DOUBLE_EQ(lc.touchdown.confirm_timeout_s, 3.0);
  try {
    deckland::parseLandingConfig("touchdown: {range_agree_m: -1}\n", "l.yaml");
    FAIL() << "accepted a negative range_agree_m";
  } catch (const deckland::InputError& e) {
    EXPECT_EQ(e.field(), "touchdown.range_agree_m");
  }
  EXPECT_THROW(deckland::parseLandingConfig("landing: {touchdown_confirmation: vibes}\n"),
               deckland::InputError);
  EXPECT_THROW(deckland::parseLandingConfig("touchdown: {spike: 3}\n"), deckland::InputError);
}
