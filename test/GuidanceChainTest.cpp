// The chain after perception and the range filter (what the ROS landing node runs): pads placed
// with the vehicle's pose at their capture time, relative heights brought to the control time,
// and what it refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "deckland/guidance_chain.h"
#include "deckland/input_error.h"
#include "deckland/landing_pipeline.h"

#include "VehicleMotion.h"

using deckland::GuidanceChain;
using deckland::GuidanceChainConfig;
using deckland::PadPlacement;

namespace {

using deckland::test::moving;

// The pad 2 m straight below a level camera mounted looking down.
deckland::PadEstimate padBelow(double t) {
  deckland::PadEstimate e;
  e.stamp_s = t;
  e.found = true;
  e.reliable = true;
  e.cMp.translation() = Eigen::Vector3d(0, 0, 2.0);
  e.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
  return e;
}

GuidanceChainConfig noSmoothing() {
  GuidanceChainConfig c;
  c.landing.state_estimate.position_tau_s = 0.0;  // the states as given
  return c;
}

GuidanceChain makeChain(const GuidanceChainConfig& c = noSmoothing()) {
  return GuidanceChain(deckland::parseMission("land 0 0\n"), c);
}

const Eigen::Isometry3d kDown = deckland::downwardCameraMount(Eigen::Vector3d::Zero());

}  // namespace

TEST(GuidanceChain, PlacesThePadWithTheVehiclePoseAtTheCaptureTime) {
  GuidanceChain chain = makeChain();
  const Eigen::Vector3d v(1.0, 0.0, 0.0);
  for (int k = 0; k <= 10; ++k) chain.addVehicleState(moving(0.1 * k, Eigen::Vector3d(0, 0, 5), v));
  // Captured at 0.5 s, when the vehicle was at x = 0.5 m (it is at 1.0 m now).
  ASSERT_EQ(chain.addPadEstimate(padBelow(0.5), kDown), PadPlacement::kPlaced);
  EXPECT_NEAR(chain.lastObservation().position_w.x(), 0.5, 1e-9);
  EXPECT_NEAR(chain.lastObservation().position_w.z(), 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(chain.lastObservation().stamp_s, 0.5);
}

// A pad pose can arrive before the odometry of its capture (two processes): it waits for it,
// rather than being placed with the previous state's attitude.
TEST(GuidanceChain, APadCapturedAfterTheNewestStateWaitsForItsState) {
  GuidanceChain chain = makeChain();
  chain.addVehicleState(moving(0.0, Eigen::Vector3d(0, 0, 5), Eigen::Vector3d::Zero()));
  ASSERT_EQ(chain.addPadEstimate(padBelow(0.1), kDown), PadPlacement::kPending);
  EXPECT_FALSE(chain.lastObservation().valid);
  // The state at the capture: tilted 0.1 rad about x (roll), 1 m further along x.
  deckland::VehicleState tilted = moving(0.1, Eigen::Vector3d(1, 0, 5), Eigen::Vector3d::Zero());
  tilted.q_wb = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX());
  chain.addVehicleState(tilted);
  ASSERT_TRUE(chain.lastObservation().valid);
  EXPECT_DOUBLE_EQ(chain.lastObservation().stamp_s, 0.1);
  const Eigen::Vector3d expected =
      tilted.position_w + tilted.q_wb * (kDown * Eigen::Vector3d(0, 0, 2));
  EXPECT_NEAR((chain.lastObservation().position_w - expected).norm(), 0.0, 1e-9);
  // Further ahead than pad_wait_s: no state will vouch for it.
  EXPECT_EQ(chain.addPadEstimate(padBelow(0.1 + noSmoothing().pad_wait_s + 0.05), kDown),
            PadPlacement::kNoState);
}

// States that come later than one image interval (a link that is slow, or stamps re-dated by
// state_estimate.stamp_delay_s): every image still waits for its own state and is placed with it.
TEST(GuidanceChain, ImagesFasterThanTheirStatesAreEachPlacedInTurn) {
  GuidanceChainConfig c = noSmoothing();
  c.landing.state_estimate.stamp_delay_s = 0.05;
  GuidanceChain chain = makeChain(c);
  const Eigen::Vector3d v(1.0, 0.0, 0.0);
  int placed = 0;
  double last_placed_stamp = -1.0;
  // States of the vehicle at t arrive, stamped, at t + 0.05 (50 Hz); images of t at t (30 Hz).
  for (int k = 0; k <= 300; ++k) {
    const double now = k * 0.001;
    if (k % 20 == 0) {
      deckland::VehicleState s = moving(now - 0.05, Eigen::Vector3d(0, 0, 5), v);
      s.stamp_s = now;
      chain.addVehicleState(s);
      if (chain.lastObservation().valid && chain.lastObservation().stamp_s > last_placed_stamp) {
        last_placed_stamp = chain.lastObservation().stamp_s;
        // Placed with the vehicle at the capture: x = capture time (1 m/s from 0).
        EXPECT_NEAR(chain.lastObservation().position_w.x(), last_placed_stamp, 1e-9);
      }
    }
    if (k % 33 == 0 && k >= 100) {
      if (chain.addPadEstimate(padBelow(now), kDown) == PadPlacement::kPending) ++placed;
    }
  }
  // Images at 0.1 .. 0.264 s: each waits and, once its state has come, was placed.
  EXPECT_EQ(placed, 6);
  EXPECT_NEAR(last_placed_stamp, 0.231, 1e-9);  // the one at 0.264 s still waits for its state
  EXPECT_EQ(chain.counters().pads_without_state, 0u);
  // Two waiting images that arrive out of order: both wait, and the later capture is placed last.
  ASSERT_EQ(chain.addPadEstimate(padBelow(0.33), kDown), PadPlacement::kPending);
  ASSERT_EQ(chain.addPadEstimate(padBelow(0.32), kDown), PadPlacement::kPending);
  deckland::VehicleState s = moving(0.34, Eigen::Vector3d(0, 0, 5), v);
  s.stamp_s = 0.39;
  chain.addVehicleState(s);
  EXPECT_DOUBLE_EQ(chain.lastObservation().stamp_s, 0.33);
  EXPECT_EQ(chain.counters().pads_without_state, 0u);
}

TEST(GuidanceChain, RefusesAPadItCannotPlaceAndKeepsTheLastOne) {
  GuidanceChain chain = makeChain();
  EXPECT_EQ(chain.addPadEstimate(padBelow(0.0), kDown), PadPlacement::kNoState);  // no odometry
  for (int k = 10; k <= 30; ++k) {
    chain.addVehicleState(moving(0.1 * k, Eigen::Vector3d(0, 0, 5), Eigen::Vector3d::Zero()));
  }
  ASSERT_EQ(chain.addPadEstimate(padBelow(2.0), kDown), PadPlacement::kPlaced);
  // Before the track, and ahead of it by more than its extrapolation.
  EXPECT_EQ(chain.addPadEstimate(padBelow(0.5), kDown), PadPlacement::kNoState);
  EXPECT_EQ(chain.addPadEstimate(padBelow(3.6), kDown), PadPlacement::kNoState);
  deckland::PadEstimate nan = padBelow(2.5);
  nan.cMp.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(chain.addPadEstimate(nan, kDown), PadPlacement::kInvalid);
  Eigen::Isometry3d sheared = kDown;
  sheared.linear()(0, 1) += 0.5;
  EXPECT_EQ(chain.addPadEstimate(padBelow(2.5), sheared), PadPlacement::kInvalid);
  deckland::PadEstimate doubtful = padBelow(2.5);
  doubtful.reliable = false;
  EXPECT_EQ(chain.addPadEstimate(doubtful, kDown), PadPlacement::kNotReliable);
  EXPECT_DOUBLE_EQ(chain.lastObservation().stamp_s, 2.0);
  EXPECT_EQ(chain.counters().pads_without_state, 3u);
  EXPECT_EQ(chain.counters().pads_invalid, 2u);
}

TEST(GuidanceChain, BringsTheRelativeHeightToTheControlTime) {
  GuidanceChain chain = makeChain();
  // Descending at 1 m/s over a still deck at z = 0.
  const Eigen::Vector3d v(0, 0, -1.0);
  for (int k = 0; k <= 10; ++k)
    chain.addVehicleState(moving(0.02 * k, Eigen::Vector3d(0, 0, 3), v));
  deckland::RangeEstimate at_capture;
  at_capture.stamp_s = 0.1;
  at_capture.valid = true;
  at_capture.stale = false;
  at_capture.height_m = 2.9;
  at_capture.velocity_mps = -1.0;
  ASSERT_TRUE(chain.addRelativeHeight(at_capture));
  const deckland::RangeEstimate now = chain.rangeAt(0.2);
  EXPECT_TRUE(now.valid);
  EXPECT_NEAR(now.height_m, 2.8, 1e-9);
  EXPECT_NEAR(now.velocity_mps, -1.0, 1e-9);
  EXPECT_DOUBLE_EQ(now.stamp_s, 0.2);
  // Received without its deck datum (as over the relative_height topic): derived at the capture
  // with the vehicle's state then (z 2.9 m at 0.1 s, 2.9 m above it: the still deck at 0 m) and
  // carried forward.
  EXPECT_NEAR(now.deck_height_w_m, 0.0, 1e-9);
  EXPECT_NEAR(now.deck_velocity_w_mps, 0.0, 1e-9);
  // Older than the one held: refused.
  at_capture.stamp_s = 0.05;
  EXPECT_FALSE(chain.addRelativeHeight(at_capture));
  EXPECT_EQ(chain.counters().heights_refused, 1u);
  // Older than range_filter.stale_timeout_s at the control time: stale, not valid.
  const double timeout = noSmoothing().landing.range_filter.stale_timeout_s;
  const deckland::RangeEstimate old = chain.rangeAt(0.1 + timeout + 0.01);
  EXPECT_TRUE(old.stale);
  EXPECT_FALSE(old.valid);
}

TEST(GuidanceChain, WithoutCompensationTheHeightIsTakenAsItCame) {
  GuidanceChainConfig c = noSmoothing();
  c.landing.latency.compensation = false;
  GuidanceChain chain = makeChain(c);
  const Eigen::Vector3d v(0, 0, -1.0);
  for (int k = 0; k <= 10; ++k)
    chain.addVehicleState(moving(0.02 * k, Eigen::Vector3d(0, 0, 3), v));
  deckland::RangeEstimate e;
  e.stamp_s = 0.1;
  e.valid = true;
  e.stale = false;
  e.height_m = 2.9;
  chain.addRelativeHeight(e);
  const deckland::RangeEstimate now = chain.rangeAt(0.2);
  EXPECT_DOUBLE_EQ(now.height_m, 2.9);
  EXPECT_DOUBLE_EQ(now.stamp_s, 0.1);
  EXPECT_TRUE(std::isnan(now.deck_height_w_m));  // the DeckEstimator derives it
}

TEST(GuidanceChain, NoSetpointWithoutAFreshStateEstimate) {
  GuidanceChain chain = makeChain();
  EXPECT_FALSE(chain.step(0.0));
  chain.addVehicleState(moving(1.0, Eigen::Vector3d(0, 0, 5), Eigen::Vector3d::Zero()));
  EXPECT_TRUE(chain.step(1.1));
  EXPECT_FALSE(chain.step(1.0 + noSmoothing().vehicle_timeout_s + 0.01));
  EXPECT_FALSE(chain.step(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(chain.counters().steps_without_state, 3u);
}

TEST(GuidanceChain, RefusesStatesGoingBackOrNotFinite) {
  GuidanceChain chain = makeChain();
  EXPECT_EQ(chain.addVehicleState(moving(1.0, Eigen::Vector3d(0, 0, 5), Eigen::Vector3d::Zero())),
            deckland::StateReject::kNone);
  EXPECT_EQ(chain.addVehicleState(moving(0.5, Eigen::Vector3d(0, 0, 5), Eigen::Vector3d::Zero())),
            deckland::StateReject::kOutOfOrder);
  deckland::VehicleState bad = moving(1.5, Eigen::Vector3d(0, 0, 5), Eigen::Vector3d::Zero());
  bad.q_wb.coeffs().setZero();  // a zero quaternion is no attitude
  EXPECT_EQ(chain.addVehicleState(bad), deckland::StateReject::kNotFinite);
  EXPECT_DOUBLE_EQ(chain.vehicle().newest().stamp_s, 1.0);
  EXPECT_EQ(chain.counters().states_refused, 2u);
}

TEST(GuidanceChain, RefusesABadConfig) {
  GuidanceChainConfig c;
  c.vehicle_timeout_s = 0.0;
  EXPECT_THROW(makeChain(c), deckland::InputError);
  c = GuidanceChainConfig{};
  c.state_history_s = -1.0;
  EXPECT_THROW(makeChain(c), deckland::InputError);
}
