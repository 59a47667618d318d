// VehicleTrack: estimates stamped on arrival re-stamped by state_estimate.stamp_delay_s, so that a
// measurement is placed with the state of its capture; the key's range checked.
#include <gtest/gtest.h>

#include <cmath>

#include "deckland/estimation/vehicle_track.h"
#include "deckland/input_error.h"

using deckland::StateSmootherConfig;
using deckland::VehicleState;
using deckland::VehicleTrack;

namespace {

// The vehicle turns: x = R sin(w t), y = R (1 - cos(w t)), so that a lag shows in position and
// velocity alike.
VehicleState turning(double t) {
  const double R = 2.0, w = 1.5;
  VehicleState s;
  s.stamp_s = t;
  s.position_w = Eigen::Vector3d(R * std::sin(w * t), R * (1 - std::cos(w * t)), 1.5);
  s.velocity_w = Eigen::Vector3d(R * w * std::cos(w * t), R * w * std::sin(w * t), 0.0);
  return s;
}

// The track's state at each capture time t, fed estimates of the vehicle at t' stamped t' + d (a
// link that stamps on arrival, d late), 50 Hz; the largest position error against the truth.
double worstError(double delay_s, double stamp_delay_s) {
  StateSmootherConfig c;
  c.position_tau_s = 0.0;  // the states as they come
  c.stamp_delay_s = stamp_delay_s;
  VehicleTrack track(c, 2.0);
  double worst = 0.0;
  for (int k = 0; k <= 200; ++k) {
    const double t = k * 0.02;
    VehicleState arrived = turning(t);
    arrived.stamp_s = t + delay_s;
    EXPECT_EQ(track.add(arrived), deckland::StateReject::kNone);
    if (k < 10) continue;
    const double capture = t + delay_s - 0.031;  // an image taken a little before the newest
    const auto s = track.at(capture);
    if (!s) {
      ADD_FAILURE() << "no state at " << capture;
      continue;
    }
    worst = std::max(worst, (s->position_w - turning(capture).position_w).norm());
  }
  return worst;
}

}  // namespace

TEST(VehicleTrack, EstimatesStampedOnArrivalAreReStampedByTheirDelay) {
  // 50 ms late: looked up at its capture, the vehicle (3 m/s) is off by ~15 cm without the key,
  // and within the interpolation's error of the 50 Hz states with it.
  EXPECT_GT(worstError(0.05, 0.0), 0.13);
  EXPECT_LT(worstError(0.05, 0.05), 0.01);
  // With true stamps, the key at 0 is exact and a wrong delay shows.
  EXPECT_LT(worstError(0.0, 0.0), 0.01);
  EXPECT_GT(worstError(0.0, 0.05), 0.13);
}

TEST(VehicleTrack, StampDelayOutOfRangeIsRefusedNamingTheField) {
  StateSmootherConfig c;
  c.stamp_delay_s = 0.2;
  try {
    c.validate();
    FAIL() << "0.2 s accepted";
  } catch (const deckland::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stamp_delay_s"), std::string::npos) << e.what();
  }
  c.stamp_delay_s = -0.01;
  EXPECT_THROW(c.validate(), deckland::InputError);
  c.stamp_delay_s = 0.1;
  EXPECT_NO_THROW(c.validate());
}
