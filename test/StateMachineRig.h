#pragma once
// The state machine tests' scripted world (Rig) and the helpers that put it in each state.

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numeric>
#include <random>

#include "LandingRecord.h"
#include "deckland/guidance/state_machine.h"
#include "deckland/input_error.h"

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

// A scripted world: the vehicle follows the setpoint perfectly (or is placed by the test), the
// pad and the range are what the test says they are.
struct Rig {
  LandingConfig cfg;
  std::unique_ptr<LandingStateMachine> sm;
  double t = 0.0;
  GuidanceInput in;
  bool seeing = false;
  Vector2d pad_xy = Vector2d::Zero();
  double pad_z = kDeckZ;  // the pad's height in the world, as vision reports it, m
  bool ranging = false;
  double range_h = 0.0, range_v = 0.0;
  bool follow = true;
  GuidanceOutput out;

  // The paper's state machine: the pad is placed (teleported) by the tests, which the pad-motion
  // filter would take for a very fast pad; PadMotionTest.cpp covers pad_motion.enabled. And the
  // paper's immediate final descent: CalmWindowTest.cpp covers the calm window (the default).
  explicit Rig(const LandingConfig& c = LandingConfig{}) : cfg(c) {
    cfg.pad_motion.enabled = false;
    cfg.landing.touchdown_timing = deckland::TouchdownTiming::kImmediate;
    // The range is scripted apart from the vehicle's height, which the height check would veto;
    // HeightConsistencyTest.cpp covers height_check.enabled.
    cfg.height_check.enabled = false;
  }

  // Start at vehicle position p with the approximate pad at the origin.
  void start(const Vector3d& p, bool approx = true) {
    sm = std::make_unique<LandingStateMachine>(cfg);
    in.vehicle.position_w = p;
    in.vehicle.stamp_s = t;
    sm->start(t, in.vehicle, approx ? std::optional<Vector2d>(Vector2d::Zero()) : std::nullopt);
  }
  // The pad seen with a horizontal error `err` from the vehicle (pad - vehicle).
  void seeWithError(const Vector2d& err) {
    seeing = true;
    pad_xy = in.vehicle.position_w.head<2>() + err;
  }
  void see(const Vector2d& xy) {
    seeing = true;
    pad_xy = xy;
  }
  void blind() { seeing = false; }
  void range(double h, double v = 0.0) {
    ranging = true;
    range_h = h;
    range_v = v;
  }
  void noRange() { ranging = false; }
  double altitude() const { return in.vehicle.position_w.z() - kDeckZ; }

  const GuidanceOutput& step() {
    t += kDt;
    in.stamp_s = t;
    in.vehicle.stamp_s = t;
    if (seeing) {
      in.pad.valid = true;
      in.pad.stamp_s = t;
      in.pad.position_w = Vector3d(pad_xy.x(), pad_xy.y(), pad_z);
    }  // else: the last observation just ages
    if (ranging) {
      in.range.valid = true;
      in.range.stale = false;
      in.range.stamp_s = t;
      in.range.height_m = range_h;
      in.range.velocity_mps = range_v;
    } else {
      in.range.valid = false;
      in.range.stale = true;
    }
    out = sm->step(in);
    if (follow && !out.setpoint.motor_cut) in.vehicle.position_w = out.setpoint.position_w;
    return out;
  }
  // Step until `pred` or max_s; returns whether pred became true.
  bool runUntil(const std::function<bool()>& pred, double max_s) {
    for (double s = 0; s < max_s; s += kDt) {
      step();
      if (pred()) return true;
    }
    return false;
  }
  bool runUntilState(LandingState s, double max_s) {
    return runUntil([&] { return sm->state() == s; }, max_s);
  }
  LandingState state() const { return sm->state(); }
  /// Transitions and events merged, in order (an event from its state to itself).
  std::vector<deckland::Transition> record() const { return deckland_test::mergedRecord(*sm); }
  deckland::Transition last() const { return record().back(); }
};

// Put a rig in each state, pad aligned, vehicle following.
inline void toHolding(Rig& r, double altitude = 3.0) {
  r.start(Vector3d(0.0, 0.0, kDeckZ + altitude));
  r.seeWithError(Vector2d(0.5, 0.0));  // misaligned: stays in holding
  r.step();
  ASSERT_EQ(r.state(), LandingState::kHolding);
}
inline void toDescending(Rig& r) {
  toHolding(r, 3.0);
  r.see(r.in.vehicle.position_w.head<2>());
  ASSERT_TRUE(r.runUntilState(LandingState::kDescending, 1.0));
}
inline void toAscending(Rig& r) {
  toHolding(r, 2.0);
  r.blind();
  r.in.pad.stamp_s = r.t - r.cfg.landing.pad_timeout_s;  // the last observation expires now
  ASSERT_TRUE(r.runUntilState(LandingState::kAscending, 2.0));
}
inline void toInspection(Rig& r) {
  r.start(Vector3d(0.0, 0.0, kDeckZ + r.cfg.landing.max_tracking_altitude_m));
  r.step();
  ASSERT_EQ(r.state(), LandingState::kInspection);
}
inline void toCompensation(Rig& r) {
  toHolding(r, r.cfg.landing.min_tracking_altitude_m);
  r.range(r.cfg.landing.min_tracking_altitude_m);
  r.see(r.in.vehicle.position_w.head<2>());
  ASSERT_TRUE(r.runUntilState(LandingState::kCompensation, 1.0));
}
inline void toLanding(Rig& r) {
  toCompensation(r);
  r.follow = false;
  r.range(r.cfg.landing.landing_height_m - 0.05, -0.2);
  r.step();
  ASSERT_EQ(r.state(), LandingState::kLanding);
}

// Into landing with the calm window's timing (the Rig's default is the paper's immediate one):
// without a heave model, the plan waits at landing_height_m.
inline void toCalmWindowLanding(Rig& r) {
  r.cfg.landing.touchdown_timing = deckland::TouchdownTiming::kCalmWindow;
  toLanding(r);
}

inline Situation seenAt(double err, double altitude) {
  Situation s;
  s.pad_seen = true;
  s.pad_recent = true;
  s.horizontal_error_m = Vector2d(err, 0.0);
  s.altitude_m = altitude;
  s.hold_altitude_m = altitude;
  s.range_ok = true;
  s.rel_height_m = altitude;
  return s;
}

}  // namespace
