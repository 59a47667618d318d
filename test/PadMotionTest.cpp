// The pad's horizontal motion (pad_motion.h) and its use by the state machine: the filter's
// convergence and refusals, the feed-forward and intercept on a pad moving at 2 m/s against the
// paper's law, the search centred on the predicted pad or (pad_motion.search: last_seen) where the
// paper centres it.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "deckland/guidance/state_machine.h"
#include "deckland/input_error.h"
#include "deckland/estimation/pad_motion.h"

using deckland::GuidanceInput;
using deckland::GuidanceOutput;
using deckland::LandingConfig;
using deckland::LandingState;
using deckland::LandingStateMachine;
using deckland::PadMotionConfig;
using deckland::PadMotionEstimator;
using deckland::PadMotionPrediction;
using deckland::PadSearch;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Vector2d kVel(2.0 * std::cos(30.0 * M_PI / 180), 2.0 * std::sin(30.0 * M_PI / 180));
const Vector2d kStart(1.0, -0.5);
Vector2d padAt(double t) { return kStart + kVel * t; }

TEST(PadMotion, ConvergesToAKnownVelocity) {
  PadMotionConfig c;
  c.accel_noise_mps2 = 0.1;  // a vessel holding its course and speed
  PadMotionEstimator m{c};
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 0.05);
  for (double t = 0; t < 10.0; t += 1.0 / 30) {
    ASSERT_TRUE(m.addPad(t, padAt(t) + Vector2d(n(rng), n(rng)), 0.05));
  }
  const double t = 10.0;
  const PadMotionPrediction p = m.predict(t);
  ASSERT_TRUE(p.valid);
  EXPECT_LT((p.velocity_w - kVel).norm(), 0.1);
  EXPECT_LT((p.position_w - padAt(t)).norm(), 0.05);
  EXPECT_LT(p.position_std_m(), 0.05);
  // The error is within 3 sigma of the filter's own velocity covariance.
  EXPECT_LT((p.velocity_w - kVel).norm(), 3.0 * std::sqrt(p.velocity_cov_m2ps2.trace()));
  // Ahead, the uncertainty grows.
  EXPECT_GT(m.predict(t + 3.0).position_std_m(), p.position_std_m());
  EXPECT_LT((m.predict(t + 1.0).position_w - padAt(t + 1.0)).norm(), 0.15);
  EXPECT_EQ(m.restarts(), 0);
}

TEST(PadMotion, PredictsThroughATurnFromTheYawRate) {
  // A vessel at 2 m/s turning at 3 deg/s, seen for 10 s, then not for 2.5 s (the final descent).
  const double v = 2.0, w = 3.0 * M_PI / 180;
  auto heading = [&](double t) { return 0.3 + w * t; };
  auto at = [&](double t) {
    return Vector2d((std::sin(heading(t)) - std::sin(0.3)) * v / w,
                    (std::cos(0.3) - std::cos(heading(t))) * v / w);
  };
  PadMotionConfig c;
  PadMotionEstimator turn{c}, straight{c};
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.01), ny(0.0, 0.005);
  for (double t = 0; t < 10.0; t += 1.0 / 30) {
    const Vector2d z = at(t) + Vector2d(n(rng), n(rng));
    ASSERT_TRUE(turn.addPad(t, z, 0.02, std::remainder(heading(t) + ny(rng), 2 * M_PI)));
    ASSERT_TRUE(straight.addPad(t, z, 0.02));  // no yaw: the constant-velocity prediction
  }
  EXPECT_TRUE(turn.turning());
  EXPECT_NEAR(turn.turnRate(), w, 0.1 * w);
  EXPECT_FALSE(straight.turning());
  const double t = 10.0 + 2.5;
  const double err_turn = (turn.predict(t).position_w - at(t)).norm();
  const double err_straight = (straight.predict(t).position_w - at(t)).norm();
  EXPECT_GT(err_straight, 0.2);  // v w t^2 / 2 = 0.33 m
  EXPECT_LT(err_turn, 0.08);
  // A steady heading (a drifting deck) stays under the threshold: constant velocity, unchanged.
  PadMotionEstimator calm{c}, plain{c};
  for (double t = 0; t < 10.0; t += 1.0 / 30) {
    const Vector2d z(0.1 * std::sin(t), 0.05 * t);
    ASSERT_TRUE(calm.addPad(t, z, 0.02, 0.2 + ny(rng)));
    ASSERT_TRUE(plain.addPad(t, z, 0.02));
  }
  EXPECT_FALSE(calm.turning());
  EXPECT_EQ(calm.predict(12.0).position_w, plain.predict(12.0).position_w);
  EXPECT_FALSE(calm.addPad(10.5, Vector2d(0, 0), 0.02, kNaN));  // NaN yaw refused
}

TEST(PadMotion, RefusesNanInfiniteNegativeAndOutOfOrder) {
  PadMotionEstimator m{PadMotionConfig{}};
  for (double t = 0; t < 2.0; t += 0.1) ASSERT_TRUE(m.addPad(t, padAt(t), 0.02));
  const PadMotionPrediction before = m.predict(2.0);
  EXPECT_FALSE(m.addPad(2.0, Vector2d(kNaN, 0.0), 0.02));
  EXPECT_FALSE(m.addPad(kNaN, padAt(2.0), 0.02));
  EXPECT_FALSE(m.addPad(2.0, padAt(2.0), kNaN));
  EXPECT_FALSE(m.addPad(2.0, padAt(2.0), -0.1));
  EXPECT_FALSE(m.addPad(2.0, Vector2d(std::numeric_limits<double>::infinity(), 0.0), 0.02));
  EXPECT_FALSE(m.addPad(0.5, padAt(0.5), 0.02));  // older than the last update
  EXPECT_FALSE(m.addApproximate(2.0, Vector2d(kNaN, 1.0)));
  const PadMotionPrediction after = m.predict(2.0);
  EXPECT_EQ(before.position_w, after.position_w);
  EXPECT_EQ(before.velocity_w, after.velocity_w);
  EXPECT_TRUE(after.position_w.allFinite());
}

TEST(PadMotion, GatesOutliersAndRestartsWhenTheyPersist) {
  PadMotionConfig c;
  c.max_outliers = 4;
  PadMotionEstimator m{c};
  double t = 0;
  for (; t < 3.0; t += 0.05) ASSERT_TRUE(m.addPad(t, padAt(t), 0.03));
  // One wild observation (3 m off) is refused and leaves the estimate on the track.
  EXPECT_FALSE(m.addPad(t, padAt(t) + Vector2d(3.0, 0.0), 0.03));
  EXPECT_LT((m.predict(t).position_w - padAt(t)).norm(), 0.05);
  t += 0.05;
  EXPECT_TRUE(m.addPad(t, padAt(t), 0.03));  // the track goes on
  EXPECT_EQ(m.outliersInARow(), 0);
  // The pad is elsewhere for good (a wrong track): after max_outliers the track restarts there.
  const Vector2d moved(20.0, 20.0);
  int refused = 0;
  for (int i = 0; i < c.max_outliers; ++i) {
    t += 0.05;
    if (!m.addPad(t, moved, 0.03)) ++refused;
  }
  EXPECT_EQ(refused, c.max_outliers - 1);
  EXPECT_EQ(m.restarts(), 1);
  EXPECT_LT((m.predict(t).position_w - moved).norm(), 1e-6);
}

TEST(PadMotion, RestartsAfterALongGap) {
  PadMotionConfig c;
  c.reset_gap_s = 2.0;
  PadMotionEstimator m{c};
  for (double t = 0; t < 2.0; t += 0.05) m.addPad(t, padAt(t), 0.03);
  // 3 s later, 5 m off the extrapolated track: a new track, not an outlier.
  const Vector2d far = padAt(5.0) + Vector2d(0.0, 5.0);
  EXPECT_TRUE(m.addPad(5.0, far, 0.03));
  EXPECT_EQ(m.restarts(), 1);
  EXPECT_LT((m.predict(5.0).position_w - far).norm(), 1e-6);
}

TEST(PadMotion, TheVesselGpsGivesTheVelocityBeforeThePadIsSeen) {
  PadMotionEstimator m{PadMotionConfig{}};
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  // A slowly varying metre-level error, as the simulator's vessel GPS has.
  Vector2d err(n(rng), n(rng));
  for (double t = 0; t < 30.0; t += 0.2) {
    err = 0.997 * err + 0.077 * Vector2d(n(rng), n(rng));
    ASSERT_TRUE(m.addApproximate(t, padAt(t) + err));
  }
  EXPECT_LT((m.predictApproximate(30.0).velocity_w - kVel).norm(), 0.4);
  ASSERT_FALSE(m.padTracked());
  ASSERT_TRUE(m.addPad(30.0, padAt(30.0), 0.03));  // the first observation
  const PadMotionPrediction p = m.predict(30.0);
  EXPECT_LT((p.velocity_w - kVel).norm(), 0.4);
  EXPECT_LT((p.position_w - padAt(30.0)).norm(), 0.01);  // the position is the pad's, not the GPS's
}

namespace {
// `pad_motion: {key: value}` is refused, naming the field and its line in landing.yaml.
void expectPadMotionKeyRefused(const std::string& key, const std::string& value) {
  try {
    deckland::parseLandingConfig("pad_motion:\n  " + key + ": " + value + "\n", "landing.yaml");
    ADD_FAILURE() << key << ": " << value << " accepted";
  } catch (const deckland::InputError& e) {
    EXPECT_EQ(e.field(), "pad_motion." + key);
    EXPECT_EQ(e.line(), 2);
  }
}
}  // namespace

TEST(PadMotion, ConfigIsValidatedAndReadStrictly) {
  PadMotionConfig c;
  c.max_ff_speed_mps = 0.0;
  EXPECT_THROW(c.validate(), deckland::InputError);
  c = PadMotionConfig{};
  c.gate_chi2 = kNaN;
  EXPECT_THROW(PadMotionEstimator{c}, deckland::InputError);
  EXPECT_FALSE(deckland::parseLandingConfig("pad_motion: {enabled: false}\n").pad_motion.enabled);
  EXPECT_DOUBLE_EQ(deckland::parseLandingConfig("pad_motion: {max_ff_speed_mps: 2.5}\n")
                       .pad_motion.max_ff_speed_mps,
                   2.5);
  try {
    deckland::parseLandingConfig("pad_motion:\n  bogus: 1\n", "landing.yaml");
    FAIL() << "unknown key accepted";
  } catch (const deckland::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bogus"), std::string::npos) << e.what();
  }
  expectPadMotionKeyRefused("turn_window_s", "31");
  expectPadMotionKeyRefused("max_track_std_m", "-1");
}

// A pad moving at 2 m/s seen by a vehicle with a position-controlled autopilot of the simulator's
// kind (velocity setpoint k (p* - p) + feed-forward, first-order velocity response), observations
// at 30 Hz captured 50 ms before they reach guidance, with 3 cm noise.
struct MovingRig {
  LandingConfig cfg;
  std::unique_ptr<LandingStateMachine> sm;
  GuidanceInput in;
  GuidanceOutput out;
  Vector2d vel = Vector2d::Zero();
  double t = 0.0;
  bool seeing = true;
  std::mt19937 rng{11};
  static constexpr double kDt = 0.02, kDeck = 0.5;

  explicit MovingRig(bool pad_motion, PadSearch search = PadSearch::kPredicted) {
    cfg.pad_motion.enabled = pad_motion;
    cfg.pad_motion.search = search;
    // A kinematic rig: its vehicle speeds up and stops without tilting, which the gust
    // feed-forward would rightly take for a disturbance (GuidanceGust.* and StateMachineGust.*
    // cover it).
    cfg.gust_ff.enabled = false;
    sm = std::make_unique<LandingStateMachine>(cfg);
    in.vehicle.position_w = Vector3d(padAt(0).x(), padAt(0).y(), kDeck + 3.0);
    sm->start(0.0, in.vehicle, padAt(0) + Vector2d(0.8, -0.6));
  }
  void step() {
    t += kDt;
    in.stamp_s = t;
    in.vehicle.stamp_s = t;
    std::normal_distribution<double> n(0.0, 0.03);
    const double frame = std::floor(t * 30.0) / 30.0 - 0.05;  // capture time of the latest frame
    if (seeing && frame > 0) {
      in.pad.valid = true;
      in.pad.stamp_s = frame;
      const Vector2d xy = padAt(frame) + Vector2d(n(rng), n(rng));
      in.pad.position_w = Vector3d(xy.x(), xy.y(), kDeck);
      in.pad.position_std_m = 0.03;
    }
    if (std::fmod(t, 0.2) < kDt) sm->setApproximatePad(padAt(t) + Vector2d(0.8, -0.6));  // GPS
    out = sm->step(in);
    const Eigen::Vector3d& sp = out.setpoint.position_w;
    Vector2d v_sp = 1.0 * (sp.head<2>() - in.vehicle.position_w.head<2>());
    if (out.setpoint.has_velocity_ff) v_sp += out.setpoint.velocity_ff_w.head<2>();
    if (v_sp.norm() > 5.0) v_sp *= 5.0 / v_sp.norm();
    vel += (v_sp - vel) * (kDt / 0.3);
    in.vehicle.position_w.head<2>() += vel * kDt;
    in.vehicle.position_w.z() = sp.z();
    in.vehicle.velocity_w = Vector3d(vel.x(), vel.y(), 0.0);
  }
  double error() const { return (padAt(t) - in.vehicle.position_w.head<2>()).norm(); }
};

struct Tracking {
  double mean_error_m = 0;
  bool descended = false;
};
// The mean error over [from_s, 40 s].
Tracking track(bool pad_motion, double from_s = 30.0) {
  MovingRig r(pad_motion, PadSearch::kPredicted);
  Tracking out;
  int n = 0;
  for (int i = 0; i < 2000; ++i) {  // 40 s
    r.step();
    if (r.sm->state() == LandingState::kDescending) out.descended = true;
    if (r.t > from_s) {
      out.mean_error_m += r.error();
      ++n;
    }
  }
  out.mean_error_m /= n;
  return out;
}

TEST(PadMotionGuidance, AlignsWithAPadMovingAt2mps) {
  const Tracking on = track(true);
  const Tracking off = track(false);
  EXPECT_TRUE(on.descended);
  EXPECT_LT(on.mean_error_m, LandingConfig{}.landing.align_enter_m);
  // The paper's law trails the pad by more.
  EXPECT_GT(off.mean_error_m, 2.0 * on.mean_error_m);
  EXPECT_GT(off.mean_error_m, LandingConfig{}.landing.align_enter_m);
}

TEST(PadMotionGuidance, FeedsThePadVelocityForwardAndKeepsTheVerticalOne) {
  MovingRig r(true);
  for (int i = 0; i < 500; ++i) r.step();
  ASSERT_TRUE(r.out.setpoint.has_velocity_ff);
  EXPECT_LT((r.out.setpoint.velocity_ff_w.head<2>() - kVel).norm(), 0.2);
  // The vertical feed-forward of the altitude ramps is still there (holding at 3 m: about 0).
  EXPECT_TRUE(std::isfinite(r.out.setpoint.velocity_ff_w.z()));
  MovingRig off(false);
  for (int i = 0; i < 500; ++i) off.step();
  EXPECT_LT(off.out.setpoint.velocity_ff_w.head<2>().norm(), 1e-12);
}

TEST(PadMotionGuidance, InitializationFeedsTheApproximatePadVelocityForward) {
  for (bool on : {true, false}) {
    MovingRig r(on);
    r.seeing = false;
    r.in.vehicle.position_w.head<2>() += Vector2d(-15.0, 8.0);  // away from the vessel
    for (int i = 0; i < 250; ++i) r.step();                     // 5 s
    ASSERT_EQ(r.sm->state(), LandingState::kInitialization);
    const Vector2d ff = r.out.setpoint.velocity_ff_w.head<2>();
    if (on) {
      EXPECT_LT((ff - kVel).norm(), 0.3);
    } else {
      EXPECT_LT(ff.norm(), 1e-12);
    }
  }
}

TEST(PadMotionGuidance, SearchCentresOnThePredictedPad) {
  for (bool on : {true, false}) {
    MovingRig r(on);
    for (int i = 0; i < 1000; ++i) r.step();  // 20 s tracking
    r.seeing = false;
    // The pad is lost: ascending. With pad_motion, the setpoint follows where the pad is now.
    while (r.sm->state() != LandingState::kAscending && r.t < 22.0) r.step();
    ASSERT_EQ(r.sm->state(), LandingState::kAscending) << on;
    for (int i = 0; i < 100; ++i) r.step();  // 2 s blind
    const double sp_to_pad = (r.out.setpoint.position_w.head<2>() - padAt(r.t)).norm();
    if (on) {
      const auto c = r.sm->searchCentre(r.t);
      ASSERT_TRUE(c.has_value());
      EXPECT_LT((*c - padAt(r.t)).norm(), 0.3);
      EXPECT_LT(sp_to_pad, 0.3);
    } else {
      EXPECT_GT(sp_to_pad, 3.0);  // held where the pad was lost, the vessel sailed on
    }
  }
  // Long lost: the track's uncertainty exceeds max_track_std_m and the approximate pad (GPS,
  // here 1 m off the pad) moved along with its velocity is the centre.
  MovingRig r(true);
  for (int i = 0; i < 1000; ++i) r.step();
  r.seeing = false;
  for (int i = 0; i < 1500; ++i) r.step();  // 30 s blind
  const auto c = r.sm->searchCentre(r.t);
  ASSERT_TRUE(c.has_value());
  EXPECT_GT(r.sm->padMotion().predict(r.t).position_std_m(), r.cfg.pad_motion.max_track_std_m);
  EXPECT_LT((*c - (padAt(r.t) + Vector2d(0.8, -0.6))).norm(), 0.5);
  EXPECT_EQ(r.sm->state(), LandingState::kInspection);
}

TEST(PadMotion, SearchSwitchIsReadValidatedAndRefused) {
  EXPECT_EQ(PadMotionConfig{}.search, PadSearch::kPredicted);
  EXPECT_EQ(deckland::parseLandingConfig("").pad_motion.search, PadSearch::kPredicted);
  EXPECT_EQ(deckland::parseLandingConfig("pad_motion: {search: last_seen}\n").pad_motion.search,
            PadSearch::kLastSeen);
  EXPECT_EQ(deckland::parseLandingConfig("pad_motion: {search: predicted}\n").pad_motion.search,
            PadSearch::kPredicted);
  EXPECT_EQ(deckland::toString(PadSearch::kLastSeen), "last_seen");
  EXPECT_EQ(deckland::toString(PadSearch::kPredicted), "predicted");
  for (const char* bad : {"nearby", "1", "[predicted]", "Last_Seen"}) {
    try {
      deckland::parseLandingConfig(std::string("pad_motion:\n  search: ") + bad + "\n",
                                   "landing.yaml");
      FAIL() << "search: " << bad << " accepted";
    } catch (const deckland::InputError& e) {
      EXPECT_EQ(e.field(), "pad_motion.search") << e.what();
      EXPECT_EQ(e.line(), 2) << e.what();
    }
  }
  PadMotionConfig c;
  c.search = static_cast<PadSearch>(7);
  EXPECT_THROW(c.validate(), deckland::InputError);
  // The shipped file spells the default out.
  EXPECT_EQ(
      deckland::loadLandingConfig(DECKLAND_SOURCE_DIR "/config/landing.yaml").pad_motion.search,
      PadMotionConfig{}.search);
}

// pad_motion.search: last_seen keeps the feed-forward of tracking but searches where the paper
// does: ascending holds the setpoint where the pad was lost (no horizontal feed-forward),
// inspection circles the approximate pad's last fix. predicted follows the pad in both.
TEST(PadMotionGuidance, SearchLastSeenHoldsWhereThePadWasLostAndCirclesTheApproximatePad) {
  for (PadSearch search : {PadSearch::kLastSeen, PadSearch::kPredicted}) {
    const bool last_seen = search == PadSearch::kLastSeen;
    MovingRig r(true, search);
    for (int i = 0; i < 1000; ++i) r.step();  // 20 s tracking
    ASSERT_TRUE(r.out.setpoint.has_velocity_ff);
    EXPECT_LT((r.out.setpoint.velocity_ff_w.head<2>() - kVel).norm(),
              0.2);  // tracking: fed forward
    r.seeing = false;
    while (r.sm->state() != LandingState::kAscending && r.t < 22.0) r.step();
    ASSERT_EQ(r.sm->state(), LandingState::kAscending);
    const Vector2d held = r.out.setpoint.position_w.head<2>();
    double moved_m = 0.0, ff_mps = 0.0;
    for (int i = 0; i < 100; ++i) {  // 2 s blind
      r.step();
      ASSERT_EQ(r.sm->state(), LandingState::kAscending);
      moved_m = std::max(moved_m, (r.out.setpoint.position_w.head<2>() - held).norm());
      ff_mps = std::max(ff_mps, r.out.setpoint.velocity_ff_w.head<2>().norm());
    }
    const double sp_to_pad = (r.out.setpoint.position_w.head<2>() - padAt(r.t)).norm();
    if (last_seen) {
      EXPECT_LT(moved_m, 1e-9);
      EXPECT_LT(ff_mps, 1e-12);
      EXPECT_GT(sp_to_pad, 3.0);
    } else {
      EXPECT_GT(moved_m, 3.0);
      EXPECT_GT(ff_mps, 1.5);
      EXPECT_LT(sp_to_pad, 0.3);
    }
    // On into inspection: the spiral around the approximate pad's last fix (last_seen) or the
    // predicted pad (predicted: here, long lost, that fix moved along with the GPS velocity, up
    // to 0.2 s x 2 m/s away from it), its radius the one of a pattern stepped alike.
    while (r.sm->state() != LandingState::kInspection && r.t < 40.0) r.step();
    ASSERT_EQ(r.sm->state(), LandingState::kInspection);
    deckland::InspectionPattern pattern(r.cfg.inspection);
    double centre_gap_m = 0.0;
    for (int i = 0; i < 50; ++i) {
      if (i > 0) r.step();  // the step that switched ran inspection's first step
      pattern.step(MovingRig::kDt);
      ASSERT_EQ(r.sm->state(), LandingState::kInspection);
      ASSERT_TRUE(r.sm->approximatePad().has_value());
      const auto predicted = r.sm->searchCentre(r.t);
      ASSERT_TRUE(predicted.has_value());
      const Vector2d centre = last_seen ? *r.sm->approximatePad() : *predicted;
      EXPECT_NEAR((r.out.setpoint.position_w.head<2>() - centre).norm(), pattern.radius_m(), 1e-6);
      centre_gap_m = std::max(centre_gap_m, (*predicted - *r.sm->approximatePad()).norm());
      const double ff = r.out.setpoint.velocity_ff_w.head<2>().norm();
      if (last_seen) {
        EXPECT_LT(ff, 1e-12);
      } else {
        EXPECT_GT(ff, 1.5);
      }
    }
    EXPECT_GT(centre_gap_m, 0.2);  // the two centres are told apart
  }
}

}  // namespace
