// The height-consistency check (height_check.h): the class on its own, then in the state machine
// in range-only touchdown mode, where a false echo would otherwise cut the motors in the air.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "StateMachineRig.h"
#include "deckland/guidance/height_check.h"
#include "deckland/landing_pipeline.h"

using deckland::HeightCheckParams;
using deckland::HeightConsistencyCheck;
using deckland::PadEstimate;
using deckland::PadObservation;
using deckland::VehicleState;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A vehicle level at height z over a pad at pad_z, the camera (downward, 6 cm under the body)
// seeing it straight below; all captured at `stamp`.
struct Scene {
  Eigen::Isometry3d bMc = deckland::downwardCameraMount(Vector3d(0.0, 0.0, -0.06));
  VehicleState vehicle;
  PadObservation pad;
  std::optional<PadEstimate> camera;

  void set(double stamp, double z, double pad_z) {
    vehicle.stamp_s = stamp;
    vehicle.position_w = Vector3d(0.0, 0.0, z);
    pad.stamp_s = stamp;
    pad.valid = true;
    pad.position_w = Vector3d(0.0, 0.0, pad_z);
    PadEstimate e;
    e.stamp_s = stamp;
    e.found = e.reliable = true;
    Eigen::Isometry3d wMp = Eigen::Isometry3d::Identity();
    wMp.translation() = pad.position_w;
    Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
    wMb.translation() = vehicle.position_w;
    e.cMp = (wMb * bMc).inverse() * wMp;
    camera = e;
  }
};

const deckland::HeightCheckVerdict& judge(HeightConsistencyCheck& c, const Scene& s, double now,
                                          double range, bool usable = true) {
  return c.update(now, s.vehicle, s.pad, s.camera, s.bMc, usable, range);
}

}  // namespace

TEST(HeightConsistency, AgreementPassesWithBothReferences) {
  HeightConsistencyCheck c{HeightCheckParams{}};
  Scene s;
  s.set(1.0, 1.5, 0.5);
  const auto& v = judge(c, s, 1.0, 1.02);
  EXPECT_TRUE(v.judged);
  EXPECT_TRUE(v.consistent) << v.why;
  EXPECT_NEAR(v.camera_m, 1.0, 1e-9);
  EXPECT_NEAR(v.odometry_m, 1.0, 1e-9);
  EXPECT_EQ(c.counters().vetoes, 0);
}

TEST(HeightConsistency, AFalseEchoOneMetreAboveTheDeckVetoes) {
  HeightConsistencyCheck c{HeightCheckParams{}};
  Scene s;
  s.set(1.0, 1.6, 0.5);  // 1.1 m above the pad; the echo of an object 1 m above the deck
  const auto& v = judge(c, s, 1.0, 0.08);
  EXPECT_TRUE(v.judged);
  EXPECT_FALSE(v.consistent);
  EXPECT_TRUE(c.vetoStarted());
  EXPECT_NE(v.why.find("the camera 1.1"), std::string::npos) << v.why;
  EXPECT_NE(v.why.find("the odometry 1.1"), std::string::npos) << v.why;
  // One veto per disagreement, counted once however long it lasts.
  judge(c, s, 1.02, 0.08);
  EXPECT_FALSE(c.vetoStarted());
  EXPECT_EQ(c.counters().vetoes, 1);
  EXPECT_EQ(c.counters().disagreeing, 2);
}

TEST(HeightConsistency, TheToleranceBoundsAgreement) {
  HeightCheckParams p;
  p.tolerance_m = 0.10;
  HeightConsistencyCheck c{p};
  Scene s;
  s.set(1.0, 1.0, 0.5);
  EXPECT_TRUE(judge(c, s, 1.0, 0.41).consistent);   // 0.09 off
  EXPECT_FALSE(judge(c, s, 1.0, 0.38).consistent);  // 0.12 off
  p.range_offset_m = -0.03;                         // the sonar 3 cm under base_link
  HeightConsistencyCheck offset{p};
  EXPECT_TRUE(judge(offset, s, 1.0, 0.38).consistent);
}

TEST(HeightConsistency, NonFiniteInputsFeedNoReferenceAndJudgeNoRange) {
  HeightConsistencyCheck c{HeightCheckParams{}};
  Scene s;
  s.set(1.0, 1.5, 0.5);
  EXPECT_FALSE(judge(c, s, 1.0, kNaN).judged);  // a NaN range is not judged: not a veto
  EXPECT_TRUE(judge(c, s, 1.0, kNaN).consistent);
  EXPECT_FALSE(judge(c, s, 1.0, 1.0, false).judged);  // nor an unusable one

  HeightConsistencyCheck cam_nan{HeightCheckParams{}};
  Scene n;
  n.set(1.0, 1.5, 0.5);
  n.camera->cMp.translation().z() = kNaN;
  const auto& a = judge(cam_nan, n, 1.0, 1.0);
  EXPECT_TRUE(std::isnan(a.camera_m));   // the camera feeds nothing...
  EXPECT_NEAR(a.odometry_m, 1.0, 1e-9);  // ...the odometry still judges
  EXPECT_FALSE(judge(cam_nan, n, 1.02, 0.0).consistent);

  HeightConsistencyCheck pad_nan{HeightCheckParams{}};
  n.set(1.0, 1.5, 0.5);
  n.pad.position_w.z() = kNaN;
  const auto& b = judge(pad_nan, n, 1.0, 1.0);
  EXPECT_TRUE(std::isnan(b.odometry_m));
  EXPECT_NEAR(b.camera_m, 1.0, 1e-9);

  HeightConsistencyCheck vehicle_nan{HeightCheckParams{}};
  n.set(1.0, 1.5, 0.5);
  n.vehicle.position_w.z() = kNaN;
  EXPECT_FALSE(judge(vehicle_nan, n, 1.0, 1.0).judged);
  n.set(1.0, 1.5, 0.5);
  n.vehicle.q_wb.coeffs().setConstant(kNaN);  // no attitude: no camera reference
  EXPECT_TRUE(std::isnan(judge(vehicle_nan, n, 1.0, 1.0).camera_m));
}

TEST(HeightConsistency, TheCameraThroughTheAttitudeAndTheVehiclesMotion) {
  HeightConsistencyCheck c{HeightCheckParams{}};
  Scene s;
  s.set(1.0, 1.5, 0.5);
  // Rolled 10 degrees, the pad straight below still: the camera's vertical distance is 1 m.
  s.vehicle.q_wb = Eigen::AngleAxisd(10.0 * M_PI / 180.0, Vector3d::UnitX());
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.linear() = s.vehicle.q_wb.toRotationMatrix();
  wMb.translation() = s.vehicle.position_w;
  Eigen::Isometry3d wMp = Eigen::Isometry3d::Identity();
  wMp.translation() = s.pad.position_w;
  s.camera->cMp = (wMb * s.bMc).inverse() * wMp;
  EXPECT_NEAR(judge(c, s, 1.0, 1.0).camera_m, 1.0, 1e-9);
  // 0.1 s later the vehicle is 5 cm lower: the camera's height is carried by it.
  s.vehicle.position_w.z() -= 0.05;
  EXPECT_NEAR(judge(c, s, 1.1, 0.95).camera_m, 0.95, 1e-9);
}

TEST(HeightConsistency, StaleReferencesAreNotUsedAndTheLastVerdictHoldsOnlySoLong) {
  HeightCheckParams p;
  p.camera_max_age_s = 0.3;
  p.pad_max_age_s = 2.5;
  p.agreement_hold_s = 1.0;
  HeightConsistencyCheck c{p};
  Scene s;
  s.set(1.0, 0.75, 0.5);
  EXPECT_TRUE(judge(c, s, 1.0, 0.25).consistent);
  // 0.5 s on, nothing new seen: the camera is too old, the pad's height still vouches.
  const auto& v = judge(c, s, 1.5, 0.25);
  EXPECT_TRUE(std::isnan(v.camera_m));
  EXPECT_FALSE(std::isnan(v.odometry_m));
  EXPECT_TRUE(v.consistent) << v.why;
  EXPECT_TRUE(judge(c, s, 3.4, 0.25).consistent);  // the pad 2.4 s old: its last
  // Beyond pad_max_age_s no reference: the last verdict (agreement) holds for agreement_hold_s...
  const auto& held = judge(c, s, 3.6, 0.25);
  EXPECT_TRUE(held.held);
  EXPECT_TRUE(held.consistent);
  // ...then the range is no longer vouched for.
  const auto& after = judge(c, s, 4.5, 0.25);
  EXPECT_FALSE(after.held);
  EXPECT_FALSE(after.consistent);
  EXPECT_NE(after.why.find("no camera or pad reference"), std::string::npos) << after.why;

  // A disagreement held likewise: no reference does not clear it.
  p.max_deck_speed_mps = 0.1;  // (the allowance grows with the age by the deck's speed)
  HeightConsistencyCheck d{p};
  s.set(1.0, 1.6, 0.5);
  EXPECT_FALSE(judge(d, s, 1.0, 0.08).consistent);
  EXPECT_FALSE(judge(d, s, 3.4, 0.08).consistent);
  const auto& still = judge(d, s, 3.6, 0.08);
  EXPECT_TRUE(still.held);
  EXPECT_FALSE(still.consistent);
}

TEST(HeightConsistency, TheDecksHeaveSeenWidensTheOdometrysAllowanceAndNoMore) {
  HeightCheckParams p;
  p.max_deck_speed_mps = 1.0;
  p.heave_window_s = 20.0;
  HeightConsistencyCheck c{p};
  Scene s;
  // 20 s of pad heights heaving 0.5 m peak to peak (period 8 s), the vehicle 1 m above its mean.
  double t = 0.0;
  for (; t < 20.0; t += 1.0 / 30.0) {
    const double deck = 0.5 + 0.25 * std::sin(2 * M_PI * t / 8.0);
    s.set(t, 1.5, deck);
    ASSERT_TRUE(judge(c, s, t, 1.5 - deck).consistent);
  }
  // The camera lost (too close): 2 s on, the deck has risen 0.35 m meanwhile: still agreement.
  s.camera.reset();
  const double deck_then = s.pad.position_w.z();
  const auto& v = judge(c, s, t + 2.0, 1.5 - deck_then - 0.35);
  EXPECT_TRUE(v.consistent) << v.why;
  EXPECT_NEAR(v.odometry_allow_m, p.tolerance_m + 0.5, 0.02);  // the span seen, not 2 m/s x 2 s
  // A 1 m false echo is beyond the heave seen.
  EXPECT_FALSE(judge(c, s, t + 2.1, 1.5 - deck_then - 1.0).consistent);
}

TEST(HeightConsistency, DisabledJudgesNothing) {
  HeightCheckParams p;
  p.enabled = false;
  HeightConsistencyCheck c{p};
  Scene s;
  s.set(1.0, 1.6, 0.5);
  const auto& v = judge(c, s, 1.0, 0.08);
  EXPECT_FALSE(v.judged);
  EXPECT_TRUE(v.consistent);
}

TEST(HeightConsistency, OutOfRangeKeysAreRefused) {
  EXPECT_THROW(deckland::parseLandingConfig("height_check: {tolerance_m: 0}\n"),
               deckland::InputError);
  EXPECT_THROW(deckland::parseLandingConfig("height_check: {heave_window_s: 1}\n"),
               deckland::InputError);
  EXPECT_NO_THROW(deckland::parseLandingConfig("height_check: {heave_window_s: 0}\n"));
}

// --- in the state machine, range-only touchdown mode ------------------------------------------

namespace {
// Range-only touchdown mode, the check on or off (the rig leaves it off: its range is scripted).
void rangeOnly(Rig& r, bool check) {
  r.cfg.landing.touchdown_confirmation = deckland::TouchdownConfirmation::kRange;
  r.cfg.height_check.enabled = check;
}

// Into compensation with the range telling the truth (the rig's pad at kDeckZ, the body origin
// over it: the range reads the altitude).
void compensating(Rig& r) {
  toCompensation(r);
  r.range(r.altitude());
}
}  // namespace

TEST(HeightConsistencyStateMachine, ATruthfulRangeLandsAsBefore) {
  Rig r;
  rangeOnly(r, true);
  compensating(r);
  ASSERT_TRUE(r.runUntil(
      [&] {
        r.range(r.altitude());
        return r.out.setpoint.motor_cut;
      },
      30.0));
  EXPECT_LT(r.altitude(), 0.15);
  EXPECT_EQ(r.sm->heightCheck().counters().vetoes, 0);
  EXPECT_GT(r.sm->heightCheck().counters().judged, 0);
}

TEST(HeightConsistencyStateMachine, AFalseEchoOneMetreUpCutsInTheAirWithoutTheCheck) {
  Rig r;
  rangeOnly(r, false);
  compensating(r);
  const bool cut = r.runUntil(
      [&] {
        r.range(std::max(0.03, r.altitude() - 0.95));
        return r.out.setpoint.motor_cut;
      },
      5.0);
  ASSERT_TRUE(cut);
  EXPECT_GT(r.altitude(), 0.8);  // the failure the check is for
}

TEST(HeightConsistencyStateMachine, AFalseEchoOneMetreUpIsVetoedThenTheLandingGoesOn) {
  Rig r;
  rangeOnly(r, true);
  compensating(r);
  for (double s = 0; s < 3.0; s += kDt) {  // the echo held for 3 s
    r.range(std::max(0.03, r.altitude() - 0.95));
    r.step();
    ASSERT_FALSE(r.out.setpoint.motor_cut) << "cut at " << r.altitude() << " m";
    ASSERT_NE(r.state(), LandingState::kLanding);
  }
  EXPECT_FALSE(r.out.height_veto.empty());
  EXPECT_GE(r.sm->heightCheck().counters().vetoes, 1);
  bool noted = false;
  for (const deckland::Event& e : r.sm->events())
    noted = noted || e.text.rfind("height check: no descent, no landing: the range says", 0) == 0;
  EXPECT_TRUE(noted);
  EXPECT_GT(r.altitude(), 0.8);  // compensation did not descend on it
  ASSERT_TRUE(r.runUntil(
      [&] {
        r.range(r.altitude());
        return r.out.setpoint.motor_cut;
      },
      30.0));
  EXPECT_LT(r.altitude(), 0.15);
}

TEST(HeightConsistencyStateMachine, AnEchoAppearingInLandingHoldsInsteadOfCutting) {
  Rig r;
  rangeOnly(r, true);
  compensating(r);
  ASSERT_TRUE(r.runUntil(
      [&] {
        r.range(r.altitude());
        return r.state() == LandingState::kLanding;
      },
      20.0));
  r.range(0.05);  // below the cut height at once, the vehicle still at landing height
  for (int i = 0; i < 50; ++i) {
    r.step();
    ASSERT_FALSE(r.out.setpoint.motor_cut);
    ASSERT_EQ(r.state(), LandingState::kLanding);  // no cut, no abort: it holds
  }
  EXPECT_GT(r.altitude(), 0.3);
  EXPECT_NE(r.last().reason.find("height check: no motor cut, no descent: the range says 0.05 m"),
            std::string::npos)
      << r.last().reason;
  EXPECT_EQ(r.sm->heightCheck().counters().vetoes, 1);
  ASSERT_TRUE(r.runUntil(  // the echo gone: the landing goes on
      [&] {
        r.range(r.altitude());
        return r.out.setpoint.motor_cut;
      },
      20.0));
  EXPECT_LT(r.altitude(), 0.15);
}
