// The landing state machine's landing: the motor-cut conditions, waiting for a level deck,
// misalignment, gusts, the attempt's timeout; stale data in each state, the start, PBVS, aborts and
// giving up, the record (transitions and events), the live approximate pad.
#include <gtest/gtest.h>

#include "StateMachineRig.h"

// --- the motor cut and its conditions
// -------------------------------------------------------------

struct CutCase {
  const char* name;
  std::function<void(Rig&)> spoil;
  LandingState to;
};
void PrintTo(const CutCase& c, std::ostream* os) { *os << c.name; }

class StateMachineNoCut : public ::testing::TestWithParam<CutCase> {};

TEST_P(StateMachineNoCut, WhenAnyLandingConditionFails) {
  Rig r;
  toLanding(r);
  r.range(0.07, -0.2);  // below the cut height
  GetParam().spoil(r);
  r.step();
  EXPECT_FALSE(r.out.setpoint.motor_cut);
  EXPECT_FALSE(r.out.landed);
  EXPECT_EQ(r.state(), GetParam().to);
  EXPECT_EQ(r.sm->aborts(), 1);
  // Aborted upward.
  for (int k = 0; k < 20; ++k) {
    r.step();
    EXPECT_FALSE(r.out.setpoint.motor_cut);
  }
  EXPECT_GE(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z());
}

INSTANTIATE_TEST_SUITE_P(
    Conditions, StateMachineNoCut,
    ::testing::Values(
        CutCase{"not_aligned",
                [](Rig& r) { r.seeWithError(Vector2d(r.cfg.landing.touchdown_align_m + 0.03, 0)); },
                LandingState::kHolding},
        CutCase{"deck_roll",
                [](Rig& r) { r.in.pad.deck_roll_rad = r.cfg.landing.max_deck_roll_rad + 0.01; },
                LandingState::kHolding},
        CutCase{"deck_pitch",
                [](Rig& r) { r.in.pad.deck_pitch_rad = -r.cfg.landing.max_deck_pitch_rad - 0.01; },
                LandingState::kHolding},
        CutCase{"too_fast",
                [](Rig& r) { r.range(0.07, -r.cfg.landing.max_touchdown_speed_mps - 0.1); },
                LandingState::kHolding},
        CutCase{"range_stale", [](Rig& r) { r.noRange(); }, LandingState::kHolding},
        CutCase{"pad_lost",
                [](Rig& r) {
                  r.blind();  // the last observation is older than landing uses
                  r.in.pad.stamp_s = r.t - r.cfg.landing.landing_pad_timeout_s - 0.01;
                },
                LandingState::kAscending},
        CutCase{"pad_invalid",
                [](Rig& r) {
                  r.blind();
                  r.in.pad.valid = false;
                },
                LandingState::kAscending},
        CutCase{"pad_nan",
                [](Rig& r) {
                  r.blind();
                  r.in.pad.position_w.x() = std::nan("");
                },
                LandingState::kAscending}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(StateMachineLanding, WaitsForALevelDeckAboveTheCutHeight) {
  Rig r;
  toLanding(r);
  r.range(0.2, 0.0);
  r.in.pad.deck_pitch_rad = r.cfg.landing.max_deck_pitch_rad + 0.02;
  for (int k = 0; k < 100; ++k) {
    r.step();
    ASSERT_EQ(r.state(), LandingState::kLanding);  // no abort above the cut height...
  }
  EXPECT_GT(r.out.setpoint.velocity_ff_w.z(), 0.0);  // ...it backs up
  r.in.pad.deck_pitch_rad = 0.0;
  for (int k = 0; k < 100; ++k) r.step();
  EXPECT_LT(r.out.setpoint.velocity_ff_w.z(), 0.0);  // level: descends
  EXPECT_EQ(r.sm->aborts(), 0);
}

TEST(StateMachineLanding, MisalignedAboveTheCutHeightAborts) {
  LandingConfig c;
  c.landing.misalign_timeout_s =
      0.0;  // the paper's immediate abort (MisalignmentWithinItsTimeout...)
  Rig r(c);
  toLanding(r);
  r.range(0.2, -0.1);
  r.seeWithError(Vector2d(0.0, r.cfg.landing.align_exit_m + 0.05));
  r.step();
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().reason.rfind("abort 1: misaligned in landing", 0), 0u);
  EXPECT_FALSE(r.out.setpoint.motor_cut);
}

// landing.misalign_timeout_s: a gust pushing the quad over align_exit_m is ridden out, not aborted.
TEST(StateMachineLanding, MisalignmentWithinItsTimeoutStopsTheDescentInsteadOfAborting) {
  LandingConfig c;
  c.landing.misalign_timeout_s = 2.0;
  Rig r(c);
  toCompensation(r);
  r.follow = false;  // the gust holds the quad off: the error stays
  const Vector2d off(r.cfg.landing.align_exit_m + 0.1, 0.0);
  r.seeWithError(off);
  for (int k = 0; k < 50; ++k) {  // 1 s
    r.seeWithError(off);
    r.step();
    ASSERT_EQ(r.state(), LandingState::kCompensation) << r.last().reason;
    EXPECT_GE(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z() - 1e-9);  // no descent
  }
  EXPECT_EQ(r.sm->aborts(), 0);
  // Back between align_enter_m and align_exit_m: still no descent (hysteresis)...
  for (int k = 0; k < 10; ++k) {
    r.seeWithError(Vector2d(0.5 * (r.cfg.landing.align_enter_m + r.cfg.landing.align_exit_m), 0));
    r.step();
    EXPECT_GE(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z() - 1e-9);
  }
  // ...within align_enter_m: the descent resumes.
  for (int k = 0; k < 20; ++k) {
    r.seeWithError(Vector2d(0.02, 0.0));
    r.step();
  }
  EXPECT_LT(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z() - 0.01);
  EXPECT_EQ(r.state(), LandingState::kCompensation);
  // Over align_exit_m for 1.5 s, back under it (not aligned) for a step, over again for 1.5 s:
  // no abort, the clock counts a continuous excursion; no descent once the commanded descent
  // has been stopped (at max_accel_mps2, then the setpoint back at the vehicle).
  const Vector2d mid(0.5 * (r.cfg.landing.align_enter_m + r.cfg.landing.align_exit_m), 0.0);
  for (int k = 0; k < 151; ++k) {
    r.seeWithError(k == 75 ? mid : off);
    r.step();
    ASSERT_EQ(r.state(), LandingState::kCompensation) << r.last().reason;
    if (k >= 25) EXPECT_GE(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z() - 1e-9);
  }
  r.seeWithError(mid);
  r.step();
  // Over align_exit_m for longer than the timeout: the paper's abort, saying so.
  const double t0 = r.t;
  ASSERT_TRUE(r.runUntil(
      [&] {
        r.seeWithError(off);
        return r.state() != LandingState::kCompensation;
      },
      3.0));
  EXPECT_NEAR(r.t - t0, 2.0, 0.1);
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().reason.rfind("abort 1: misaligned in compensation for over 2 s", 0), 0u)
      << r.last().reason;
  // In landing: back to compensation, not an abort; the descent waits there.
  Rig l(c);
  toLanding(l);
  l.range(l.cfg.landing.landing_height_m - 0.05, 0.0);
  l.seeWithError(Vector2d(0.0, l.cfg.landing.align_exit_m + 0.05));
  l.step();
  EXPECT_EQ(l.state(), LandingState::kCompensation);
  EXPECT_EQ(l.sm->aborts(), 0);
  EXPECT_NE(l.last().reason.find("back to compensation"), std::string::npos) << l.last().reason;
  l.step();
  EXPECT_EQ(l.state(), LandingState::kCompensation);
  EXPECT_GE(l.out.setpoint.position_w.z(), l.in.vehicle.position_w.z() - 1e-9);
  EXPECT_FALSE(l.out.setpoint.motor_cut);
}

TEST(StateMachineTransitions, CompensationTimesOut) {
  Rig r;
  toCompensation(r);
  r.follow = false;
  r.range(r.cfg.landing.landing_height_m - 0.05, 0.0);
  r.in.pad.deck_roll_rad = r.cfg.landing.max_deck_roll_rad + 0.1;  // waits for a level deck
  ASSERT_TRUE(r.runUntil([&] { return r.state() != LandingState::kCompensation; },
                         r.cfg.landing.max_attempt_s + 1));
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().reason.rfind("abort 1: no landing within", 0), 0u);
  EXPECT_NEAR(r.last().stamp_s - r.record()[r.record().size() - 2].stamp_s,
              r.cfg.landing.max_attempt_s, 2 * kDt);
}

// Landing's blind end: the vehicle's side of eq. (3) is the position estimate at every step. A
// jump of the position estimate (a GPS-like estimate's noise, an EKF reset) takes the quad out of
// touchdown alignment; a velocity alone, the position estimate still, does not move the error.
namespace {
// A rig in landing 0.2 m above the deck, 0.02 m off the pad, which has just gone out of sight.
std::unique_ptr<Rig> blindInLanding() {
  auto r = std::make_unique<Rig>(LandingConfig{});
  toLanding(*r);
  r->range(0.2, -0.2);
  r->seeWithError(Vector2d(0.02, 0.0));
  for (int k = 0; k < 5; ++k) r->step();
  r->blind();
  return r;
}
}  // namespace

TEST(StateMachineLanding, BlindTheErrorIsReadFromThePositionEstimate) {
  {
    const std::unique_ptr<Rig> rig = blindInLanding();
    Rig& r = *rig;
    while (r.t < r.in.pad.stamp_s + r.cfg.landing.pad_timeout_s + 0.1) r.step();
    ASSERT_EQ(r.state(), LandingState::kLanding);
    r.in.vehicle.position_w.x() += 0.2;  // the estimate jumps, the vehicle did not move
    r.step();
    EXPECT_EQ(r.state(), LandingState::kCompensation);
    EXPECT_EQ(r.last().reason.rfind("pad unseen and not aligned for touchdown (0.18 m)", 0), 0u)
        << r.last().reason;
  }
  {
    // Blind at 0.5 m/s by the velocity estimate, the position estimate still: still aligned.
    const std::unique_ptr<Rig> rig = blindInLanding();
    Rig& r = *rig;
    r.in.vehicle.velocity_w = Vector3d(0.5, 0.0, 0.0);
    EXPECT_FALSE(r.runUntilState(LandingState::kCompensation, 1.0)) << r.last().reason;
  }
}

// landing.touchdown_pad_age_s: blind longer than it, aligned by the estimate, the final descent
// stops. With reacquire_climb, back to compensation (not an abort), which climbs to see the pad;
// without it, landing holds above the deck. Below the cut height (the deck heaving up to the
// vehicle) the cut still comes on the last observation: on the deck the cut is the safe end.
TEST(StateMachineLanding, BlindPastTheTouchdownPadAgeNeverDescendsFurther) {
  {
    const std::unique_ptr<Rig> rig = blindInLanding();
    Rig& r = *rig;
    const double blind_from = r.in.pad.stamp_s;
    ASSERT_TRUE(
        r.runUntilState(LandingState::kCompensation, r.cfg.landing.touchdown_pad_age_s + 0.5));
    EXPECT_FALSE(r.out.setpoint.motor_cut);
    EXPECT_NEAR(r.t - blind_from, r.cfg.landing.touchdown_pad_age_s, 2 * kDt);
    EXPECT_EQ(r.last().reason.rfind("pad unseen for 1.5", 0), 0u) << r.last().reason;
    EXPECT_NE(r.last().reason.find("over touchdown_pad_age_s"), std::string::npos);
    EXPECT_EQ(r.sm->aborts(), 0);
  }
  {
    LandingConfig c;
    c.landing.reacquire_climb = false;
    Rig r(c);
    toLanding(r);
    r.range(0.2, 0.0);
    r.seeWithError(Vector2d(0.02, 0.0));
    for (int k = 0; k < 5; ++k) r.step();
    r.blind();
    const double blind_from = r.in.pad.stamp_s;
    while (r.t < blind_from + c.landing.touchdown_pad_age_s + 0.5) {
      r.step();
      ASSERT_EQ(r.state(), LandingState::kLanding);
    }
    EXPECT_GE(r.out.setpoint.velocity_ff_w.z(), -1e-9);  // no descent on the old observation
    r.range(0.07, -0.2);                                 // below the cut height
    r.step();
    EXPECT_TRUE(r.out.setpoint.motor_cut) << r.last().reason;
    EXPECT_EQ(r.sm->aborts(), 0);
  }
}

// gust_ff: the observer's offset is in the setpoint over the pad, never in initialization's
// transit, never with the motors cut, and the laws' own setpoint is the same with it off.
TEST(StateMachineGust, TheOffsetIsAddedToTheSetpointOverThePadOnly) {
  LandingConfig on, off;
  on.gust_ff.enabled = true;
  off.gust_ff.enabled = false;
  Rig a(on), b(off);  // the same inputs
  auto stepBoth = [&](int n) {
    for (int k = 0; k < n; ++k) {
      a.step();
      b.step();
    }
  };
  const double pitch = std::atan(0.5 / 9.81);  // a wind towards -x held by the autopilot
  a.start(Vector3d(0.0, 0.0, kDeckZ + 3.0));
  b.start(Vector3d(0.0, 0.0, kDeckZ + 3.0));
  for (Rig* r : {&a, &b}) {
    r->follow = false;
    r->in.vehicle.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(pitch, Vector3d::UnitY()));
  }
  stepBoth(1);
  ASSERT_EQ(a.state(), LandingState::kInitialization);
  stepBoth(10);
  ASSERT_EQ(a.state(), LandingState::kInitialization);
  EXPECT_EQ(a.out.setpoint.position_w, b.out.setpoint.position_w);  // transit: none
  // Over the pad (holding), level first: no disturbance, the same setpoint.
  for (Rig* r : {&a, &b}) {
    r->in.vehicle.q_wb = Eigen::Quaterniond::Identity();
    r->seeWithError(Vector2d(0.5, 0.0));
  }
  stepBoth(1);
  ASSERT_EQ(a.state(), LandingState::kHolding);
  stepBoth(5);
  EXPECT_LT((a.out.setpoint.position_w - b.out.setpoint.position_w).norm(), 1e-12);
  // The wind rises: the setpoint is moved into it by the observer's offset, and only by it.
  for (Rig* r : {&a, &b}) {
    r->in.vehicle.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(pitch, Vector3d::UnitY()));
  }
  stepBoth(18);
  ASSERT_EQ(a.state(), LandingState::kHolding);
  const Vector2d offset = a.sm->gustFeedForward().offset_w();
  EXPECT_GT(offset.x(), 0.15);
  const Vector3d diff = a.out.setpoint.position_w - b.out.setpoint.position_w;
  EXPECT_NEAR(diff.x(), offset.x(), 1e-12);
  EXPECT_NEAR(diff.y(), offset.y(), 1e-12);
  EXPECT_NEAR(diff.z(), 0.0, 1e-12);
  EXPECT_EQ(b.sm->gustFeedForward().offset_w(), Vector2d::Zero());
}

TEST(StateMachineGust, NoOffsetOnceTheMotorsAreCut) {
  LandingConfig c;
  c.gust_ff.enabled = true;
  Rig r(c);
  toLanding(r);
  r.in.vehicle.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Vector3d::UnitY()));
  // The rig moves its vehicle with a zero velocity, which the observer takes for an odometry
  // without its twist once it has moved (GuidanceGust.AnOdometryWithoutItsTwist...): a descent's
  // velocity, as a real estimate has, and the observer runs.
  r.in.vehicle.velocity_w = Vector3d(0.0, 0.0, -0.2);
  r.range(0.2, -0.2);
  r.see(r.in.vehicle.position_w.head<2>());
  for (int k = 0; k < 6; ++k) r.step();
  ASSERT_EQ(r.state(), LandingState::kLanding);
  ASSERT_GT(r.sm->gustFeedForward().offset_w().norm(), 0.05);
  const Vector2d xy = r.in.vehicle.position_w.head<2>();
  r.range(0.08, -0.2);
  r.step();
  ASSERT_TRUE(r.out.setpoint.motor_cut) << r.last().reason;
  EXPECT_LT((r.out.setpoint.position_w.head<2>() - xy).norm(), 0.02);
}

TEST(StateMachineLanding, AttemptTimesOut) {
  Rig r;
  toLanding(r);
  r.range(r.cfg.landing.landing_height_m - 0.05, 0.0);
  r.in.pad.deck_roll_rad = r.cfg.landing.max_deck_roll_rad + 0.1;  // never level
  ASSERT_TRUE(r.runUntil([&] { return r.state() != LandingState::kLanding; },
                         r.cfg.landing.max_attempt_s + 1));
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_NE(r.last().reason.find("no landing within"), std::string::npos);
  Situation s;
  s.attempt_s = r.cfg.landing.max_attempt_s + 0.01;
  EXPECT_TRUE(tr::attemptTimedOut(s, r.cfg.landing));
  s.attempt_s = r.cfg.landing.max_attempt_s - 0.01;
  EXPECT_FALSE(tr::attemptTimedOut(s, r.cfg.landing));
}
// --- stale data in each state: a safe action, never a blind descent
// -------------------------------

class StateMachineStale : public ::testing::TestWithParam<LandingState> {};

TEST_P(StateMachineStale, DataGoingStaleNeverDescends) {
  Rig r;
  switch (GetParam()) {
    case LandingState::kInitialization:
      r.start(Vector3d(-2.0, 1.0, 1.0));
      r.step();
      break;
    case LandingState::kInspection:
      toInspection(r);
      break;
    case LandingState::kHolding:
      toHolding(r, 2.0);
      break;
    case LandingState::kDescending:
      toDescending(r);
      break;
    case LandingState::kAscending:
      toAscending(r);
      break;
    case LandingState::kCompensation:
      toCompensation(r);
      break;
    case LandingState::kLanding:
      toLanding(r);
      break;
  }
  ASSERT_EQ(r.state(), GetParam());
  r.follow = true;
  r.blind();
  r.noRange();
  // The last pad observation is usable until pad_timeout_s; from then on the data is stale.
  const double stale_at = r.in.pad.stamp_s + r.cfg.landing.pad_timeout_s;
  while (r.t + kDt <= stale_at) r.step();
  const double z_start = r.in.vehicle.position_w.z();
  for (int k = 0; k < 400; ++k) {
    const double z = r.in.vehicle.position_w.z();
    r.step();
    EXPECT_GE(r.out.setpoint.position_w.z(), z - 1e-9)
        << "descent with stale data in " << deckland::toString(r.state()) << " at k=" << k;
    EXPECT_FALSE(r.out.setpoint.motor_cut);
  }
  EXPECT_GE(r.in.vehicle.position_w.z(), z_start);
  // Ends climbing or searching at the maximum tracking altitude.
  const LandingState s = r.state();
  EXPECT_TRUE(s == LandingState::kAscending || s == LandingState::kInspection ||
              s == LandingState::kInitialization)
      << deckland::toString(s);
}

INSTANTIATE_TEST_SUITE_P(AllStates, StateMachineStale,
                         ::testing::ValuesIn(deckland::allLandingStates()), [](const auto& info) {
                           return std::string(deckland::toString(info.param));
                         });

TEST(StateMachineStale, RangeStaleAtMinimumAltitudeHolds) {
  // The range goes stale in compensation, vision stays: abort, back off, descend again with
  // vision to the minimum tracking altitude, and hold there; never lower, never compensation.
  Rig r;
  toCompensation(r);
  r.noRange();
  const double floor_z = kDeckZ + r.cfg.landing.min_tracking_altitude_m;
  double top = 0;
  for (int k = 0; k < 1000; ++k) {
    r.step();
    EXPECT_GE(r.out.setpoint.position_w.z(), floor_z - 1e-9);
    EXPECT_NE(r.state(), LandingState::kCompensation);
    EXPECT_NE(r.state(), LandingState::kLanding);
    top = std::max(top, r.altitude());
  }
  EXPECT_GE(top, r.cfg.landing.min_tracking_altitude_m + r.cfg.landing.abort_backoff_m -
                     r.cfg.landing.altitude_tolerance_m);
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_NEAR(r.altitude(), r.cfg.landing.min_tracking_altitude_m, 1e-6);
  EXPECT_EQ(r.sm->aborts(), 1);
}

TEST(StateMachineStale, InvalidVehicleStateHoldsTheSetpoint) {
  Rig r;
  toDescending(r);
  const Vector3d sp = r.out.setpoint.position_w;
  const auto n = r.record().size();
  r.in.vehicle.position_w.z() = std::nan("");
  r.follow = false;
  r.step();
  EXPECT_FALSE(r.out.input_ok);
  EXPECT_EQ(r.out.setpoint.position_w, sp);
  EXPECT_EQ(r.record().size(), n);
  EXPECT_FALSE(r.out.setpoint.motor_cut);
}

TEST(StateMachineStale, OldVehicleStateHoldsTheSetpoint) {
  Rig r;
  toDescending(r);
  r.follow = false;
  r.step();
  const Vector3d sp = r.out.setpoint.position_w;
  r.t += 1.0;  // the autopilot's state stops arriving: a second later...
  r.in.stamp_s = r.t;
  r.in.pad.stamp_s = r.t;
  const GuidanceOutput out = r.sm->step(r.in);  // ...with the vehicle stamp a second old
  EXPECT_FALSE(out.input_ok);
  EXPECT_EQ(out.setpoint.position_w, sp);
  EXPECT_EQ(out.state, LandingState::kDescending);
}

// --- without an approximate pad position, and the PBVS law through the machine
// --------------------

TEST(StateMachineStart, WithoutApproximatePadSearchesAroundTheStart) {
  Rig r;
  r.start(Vector3d(2.0, -1.0, kDeckZ + r.cfg.landing.max_tracking_altitude_m), false);
  r.step();
  EXPECT_EQ(r.state(), LandingState::kInspection);
  EXPECT_FALSE(r.sm->approximatePad().has_value());
  for (int k = 0; k < 200; ++k) {
    r.step();
    const double radius = (r.out.setpoint.position_w.head<2>() - Vector2d(2.0, -1.0)).norm();
    EXPECT_GE(radius, r.cfg.inspection.start_radius_m - 1e-9);
    EXPECT_LE(radius, r.cfg.inspection.start_radius_m + r.cfg.inspection.radius_step_m);
  }
}

TEST(StateMachinePbvs, TracksWithTheCameraEstimateAndHoldsWithoutIt) {
  LandingConfig c;
  c.landing.horizontal_law = deckland::HorizontalLaw::kPbvs;
  Rig r(c);
  r.follow = false;
  toHolding(r, 3.0);
  // Camera looking straight down, pad 0.5 m ahead in x (world): without a camera estimate the
  // horizontal setpoint is held...
  r.in.bMc.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  const Vector2d held = r.out.setpoint.position_w.head<2>();
  r.seeWithError(Vector2d(0.5, 0.0));
  r.step();
  EXPECT_EQ(r.out.setpoint.position_w.head<2>(), held);
  // ...with one, PBVS moves it towards the pad: lambda * lead_time * e.
  deckland::PadEstimate est;
  est.found = true;
  est.reliable = true;
  est.stamp_s = r.t + kDt;
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.translation() = r.in.vehicle.position_w;
  Eigen::Isometry3d wMp = Eigen::Isometry3d::Identity();
  wMp.translation() = Vector3d(r.pad_xy.x(), r.pad_xy.y(), kDeckZ);
  est.cMp = (wMb * r.in.bMc).inverse() * wMp;
  r.in.pad_camera = est;
  r.step();
  const Vector2d expected = r.in.vehicle.position_w.head<2>() +
                            c.pbvs.lead_time_s * c.pbvs.lambda_per_s * Vector2d(0.5, 0.0);
  EXPECT_NEAR((r.out.setpoint.position_w.head<2>() - expected).norm(), 0.0, 1e-9);
  // An unreliable estimate is not used.
  r.in.pad_camera->reliable = false;
  r.in.pad_camera->stamp_s = r.t + kDt;
  const Vector2d before = r.out.setpoint.position_w.head<2>();
  r.step();
  EXPECT_EQ(r.out.setpoint.position_w.head<2>(), before);
}

// --- aborts and giving up
// -------------------------------------------------------------------------

TEST(StateMachineAborts, GivesUpAfterMaxAborts) {
  LandingConfig c;
  c.landing.max_aborts = 3;
  c.landing.misalign_timeout_s = 0.0;  // each misalignment an abort at once
  Rig r(c);
  toCompensation(r);
  for (int attempt = 1; attempt <= 3; ++attempt) {
    // Misaligned: abort.
    r.seeWithError(Vector2d(1.0, 0.0));
    r.step();
    EXPECT_EQ(r.sm->aborts(), attempt);
    if (attempt < 3) {
      EXPECT_FALSE(r.sm->gaveUp());
      // Realign: holding -> descending -> holding -> compensation again.
      r.follow = true;
      r.see(r.in.vehicle.position_w.head<2>());
      ASSERT_TRUE(r.runUntilState(LandingState::kCompensation, 30.0)) << attempt;
    }
  }
  EXPECT_TRUE(r.sm->gaveUp());
  EXPECT_TRUE(r.out.gave_up);
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_NE(r.last().reason.find("gave up after 3 aborts"), std::string::npos);
  // Perfect conditions from now on: it stays at the safe altitude, no transition, no cut.
  const auto n = r.record().size();
  r.see(r.in.vehicle.position_w.head<2>());
  r.range(0.05, 0.0);
  for (int k = 0; k < 1000; ++k) {
    r.step();
    EXPECT_FALSE(r.out.setpoint.motor_cut);
  }
  EXPECT_EQ(r.record().size(), n);
  EXPECT_NEAR(r.altitude(), c.landing.max_tracking_altitude_m, 1e-6);
}

// --- the log, the time in each state, the live approximate pad
// -------------------------------------

TEST(StateMachineLog, EveryTransitionLoggedAndTimeAccounted) {
  Rig r;
  r.start(Vector3d(-2.0, 1.0, 1.0));
  r.runUntilState(LandingState::kInspection, 30);
  r.see(Vector2d(1.0, 1.0));
  r.runUntilState(LandingState::kDescending, 5);
  r.blind();
  r.runUntilState(LandingState::kAscending, 5);
  const auto& log = r.record();
  ASSERT_GE(log.size(), 5u);
  EXPECT_EQ(log[0].from, LandingState::kInitialization);  // the start
  EXPECT_EQ(log[0].to, LandingState::kInitialization);
  LandingState at = LandingState::kInitialization;
  for (std::size_t i = 1; i < log.size(); ++i) {
    EXPECT_EQ(log[i].from, at) << i;
    EXPECT_FALSE(log[i].reason.empty()) << i;
    EXPECT_GE(log[i].stamp_s, log[i - 1].stamp_s) << i;
    at = log[i].to;
  }
  EXPECT_EQ(at, r.state());
  const auto& times = r.sm->timeInStates();
  EXPECT_NEAR(std::accumulate(times.begin(), times.end(), 0.0), r.t, 1e-9);
  EXPECT_GT(times[static_cast<std::size_t>(LandingState::kInspection)], 0.0);
  EXPECT_GT(times[static_cast<std::size_t>(LandingState::kInitialization)], 0.0);
}

// log() holds the switches only; the start and the motor cut are events of the state they
// happened in; record() merges both in the order they happened.
TEST(StateMachineLog, TransitionsAndEventsAreKeptApartAndMergedInOrder) {
  Rig r;
  toLanding(r);
  r.range(0.08, -0.25);
  r.step();
  ASSERT_TRUE(r.out.landed);
  const auto& log = r.sm->log();
  const auto& events = r.sm->events();
  ASSERT_FALSE(log.empty());
  for (const auto& t : log) EXPECT_NE(t.from, t.to) << t.reason;
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events.front().state, LandingState::kInitialization);
  EXPECT_EQ(events.front().text, "start above the approximate pad position");
  EXPECT_DOUBLE_EQ(events.front().stamp_s, 0.0);
  EXPECT_EQ(events.back().state, LandingState::kLanding);
  EXPECT_EQ(events.back().text.rfind("motor cut: relative height 0.08 m", 0), 0u)
      << events.back().text;
  EXPECT_DOUBLE_EQ(events.back().stamp_s, r.t);
  // The record: the start first, the switches in order, the cut last.
  const auto& record = r.sm->record();
  ASSERT_EQ(record.size(), log.size() + events.size());
  EXPECT_TRUE(record.front().event);
  EXPECT_EQ(record.front().index, 0u);
  EXPECT_TRUE(record.back().event);
  EXPECT_EQ(record.back().index, 1u);
  for (std::size_t i = 1; i + 1 < record.size(); ++i) {
    EXPECT_FALSE(record[i].event) << i;
    EXPECT_EQ(record[i].index, i - 1) << i;
  }
  EXPECT_EQ(r.out.reason, events.back().text);
}

TEST(StateMachineApproxPad, InitializationAndInspectionFollowTheLiveEstimate) {
  Rig r;
  r.start(Vector3d(0.0, 0.0, 1.0));
  for (int k = 0; k < 20; ++k) r.step();
  r.sm->setApproximatePad(Vector2d(5.0, -3.0));
  ASSERT_TRUE(r.runUntilState(LandingState::kInspection, 30.0));
  EXPECT_LE(r.sm->situation().distance_to_target_m, r.cfg.landing.position_tolerance_m);
  for (int k = 0; k < 100; ++k) r.step();
  r.sm->setApproximatePad(Vector2d(6.0, -3.0));  // the vessel moved
  r.step();
  const double radius = (r.out.setpoint.position_w.head<2>() - Vector2d(6.0, -3.0)).norm();
  // Still on the first circles, now around the new centre.
  EXPECT_GE(radius, r.cfg.inspection.start_radius_m - 1e-9);
  EXPECT_LE(radius, r.cfg.inspection.start_radius_m + r.cfg.inspection.radius_step_m);
}
