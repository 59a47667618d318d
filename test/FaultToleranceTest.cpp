// Sensor faults (rangefinder dropouts and glitches, gusts) met by the state machine and the range
// filter: the motor cut reads the height at the last range reading too, and the final descent goes
// on only while aligned for touchdown (docs/results.md, the fault sweep).
#include <gtest/gtest.h>

#include <cmath>

#include "deckland/guidance/state_machine.h"
#include "deckland/estimation/range_filter.h"

using deckland::GuidanceInput;
using deckland::GuidanceOutput;
using deckland::LandingConfig;
using deckland::LandingState;
using deckland::LandingStateMachine;
using deckland::Situation;
using deckland::StateMachineParams;
using Eigen::Vector2d;
using Eigen::Vector3d;
namespace tr = deckland::transitions;

namespace {
constexpr double kDeckZ = 0.5;
constexpr double kDt = 0.02;

Situation landingSituation(const StateMachineParams& p) {
  Situation s;
  s.pad_seen = true;
  s.pad_recent = true;
  s.range_ok = true;
  s.rel_height_m = p.cut_height_m - 0.01;
  s.rel_velocity_mps = -0.2;
  return s;
}

// A machine driven into landing over a level deck, the vehicle placed by the test; the paper's
// immediate final descent (the calm window's is in CalmWindowTest.cpp).
LandingConfig paperDescent() {
  LandingConfig c;
  c.landing.touchdown_timing = deckland::TouchdownTiming::kImmediate;
  // The rig scripts the range apart from the vehicle's height (HeightConsistencyTest.cpp covers
  // the height check).
  c.height_check.enabled = false;
  return c;
}
struct LandingRig {
  LandingConfig cfg = paperDescent();
  LandingStateMachine sm{cfg};
  GuidanceInput in;
  double t = 0.0;
  GuidanceOutput out;

  void step(double rel_height_m, double rel_velocity_mps, const Vector2d& pad_minus_vehicle) {
    t += kDt;
    in.stamp_s = t;
    in.vehicle.stamp_s = t;
    in.pad.valid = true;
    in.pad.stamp_s = t;
    in.pad.position_w = Vector3d(in.vehicle.position_w.x() + pad_minus_vehicle.x(),
                                 in.vehicle.position_w.y() + pad_minus_vehicle.y(), kDeckZ);
    in.range.valid = true;
    in.range.stale = false;
    in.range.stamp_s = t;
    in.range.height_m = rel_height_m;
    in.range.velocity_mps = rel_velocity_mps;
    in.range.reading_height_m = rel_height_m;
    out = sm.step(in);
  }
  // Holding at the minimum tracking altitude, then compensation, then landing.
  void toLanding() {
    const double h = cfg.landing.min_tracking_altitude_m;
    in.vehicle.position_w = Vector3d(0.0, 0.0, kDeckZ + h);
    sm.start(t, in.vehicle, Vector2d::Zero());
    for (int i = 0; i < 200 && sm.state() != LandingState::kCompensation; ++i) {
      step(h, 0.0, Vector2d::Zero());
    }
    ASSERT_EQ(sm.state(), LandingState::kCompensation);
    const double below = cfg.landing.landing_height_m - 0.05;
    in.vehicle.position_w.z() = kDeckZ + below;
    step(below, -0.2, Vector2d::Zero());
    ASSERT_EQ(sm.state(), LandingState::kLanding);
  }
};
}  // namespace

TEST(StateMachineFaultTolerance, MotorCutNeedsTheHeightAtTheLastReadingUnderTheCutHeightToo) {
  // All-together seed 9: a prediction over a late reading read 9 cm while the reading said 18 cm.
  const StateMachineParams p;
  Situation s = landingSituation(p);
  EXPECT_TRUE(tr::touchdownCheck(s, p).all());  // not given (NaN): the predicted height alone
  s.rel_height_at_reading_m = p.cut_height_m + 0.08;
  EXPECT_FALSE(tr::touchdownCheck(s, p).below_cut_height);
  EXPECT_EQ(tr::touchdownCheck(s, p).failed(), "not below the cut height");
  s.rel_height_at_reading_m = p.cut_height_m - 0.005;
  EXPECT_TRUE(tr::touchdownCheck(s, p).all());
}

TEST(StateMachineFaultTolerance, LandingDoesNotCutOnAPredictionTheLastReadingContradicts) {
  LandingRig r;
  r.toLanding();
  // The filter predicts 8 cm, its last reading said 18 cm: no cut, and no abort either (the
  // predicted height is not below the cut height on its own evidence).
  r.t += kDt;
  r.in.stamp_s = r.in.vehicle.stamp_s = r.in.pad.stamp_s = r.in.range.stamp_s = r.t;
  r.in.range.height_m = 0.08;
  r.in.range.velocity_mps = -0.5;
  r.in.range.reading_height_m = 0.18;
  r.out = r.sm.step(r.in);
  EXPECT_FALSE(r.out.setpoint.motor_cut) << r.out.reason;
  EXPECT_EQ(r.sm.state(), LandingState::kLanding) << r.out.reason;
  // Once the reading itself is under the cut height, the motors are cut.
  r.step(0.08, -0.2, Vector2d::Zero());
  EXPECT_TRUE(r.out.setpoint.motor_cut) << r.out.reason;
}

TEST(StateMachineFaultTolerance, FinalDescentWaitsWhileNotAlignedForTouchdown) {
  // Gusts seed 8: 0.27 m off the pad (under align_exit_m, over touchdown_align_m) the final
  // descent went on and a gust put a foot on the deck's edge. Now it climbs back towards
  // landing_height_m until aligned within touchdown_align_m, and stays in landing.
  LandingRig r;
  r.toLanding();
  const StateMachineParams& p = r.cfg.landing;
  const Vector2d off(0.5 * (p.touchdown_align_m + p.align_exit_m), 0.0);
  ASSERT_GT(off.norm(), p.touchdown_align_m);
  ASSERT_LT(off.norm(), p.align_exit_m);
  r.in.vehicle.position_w.z() = kDeckZ + 0.2;
  for (int i = 0; i < 25; ++i) r.step(0.2, 0.0, off);
  EXPECT_EQ(r.sm.state(), LandingState::kLanding) << r.out.reason;
  EXPECT_GT(r.out.setpoint.velocity_ff_w.z(), 0.0);  // upwards, to landing_height_m
  EXPECT_GT(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z());
  // Aligned within touchdown_align_m: the descent resumes.
  for (int i = 0; i < 25; ++i) r.step(0.2, 0.0, Vector2d(0.5 * p.touchdown_align_m, 0.0));
  EXPECT_LT(r.out.setpoint.velocity_ff_w.z(), 0.0);
}

TEST(RangeFilterFaultTolerance, ReadingHeightIsTheStateAtTheLastReadingNotThePrediction) {
  deckland::RangeFilter f(deckland::RangeFilterConfig{});
  double t = 0.0;
  for (int i = 0; i < 30; ++i, t += 1.0 / 30) f.update(t, 1.0 - 0.5 * t);  // closing at 0.5 m/s
  const double last = t - 1.0 / 30;
  const deckland::RangeEstimate at = f.estimate(last);
  EXPECT_NEAR(at.reading_height_m, at.height_m, 1e-12);
  EXPECT_NEAR(at.reading_height_m, f.state()(0), 1e-12);
  const deckland::RangeEstimate later = f.estimate(last + 0.15);  // 150 ms without a reading
  EXPECT_NEAR(later.reading_height_m, f.state()(0), 1e-12);
  EXPECT_LT(later.height_m, later.reading_height_m - 0.05);  // predicted on at about -0.5 m/s
  // Its velocity is the one at the last reading (constant-velocity prediction): of that time.
  EXPECT_DOUBLE_EQ(at.velocity_stamp_s, last);
  EXPECT_DOUBLE_EQ(later.velocity_stamp_s, last);
  EXPECT_DOUBLE_EQ(later.velocity_mps, at.velocity_mps);
}
