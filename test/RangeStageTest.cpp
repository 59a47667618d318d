// The range stage (what the ROS range_filter node runs) and the vehicle track each stage keeps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "deckland/estimation/range_stage.h"
#include "deckland/estimation/vehicle_track.h"

#include "VehicleMotion.h"

using deckland::test::moving;

// The range stage is the compensated filter fed with its own track of the vehicle's states.
TEST(RangeStage, IsTheCompensatedFilterWithItsOwnStates) {
  const deckland::LandingConfig config;
  deckland::RangeStage stage(config, 2.0);
  deckland::CompensatedRangeFilter filter(config.range_filter, config.latency);
  deckland::VehicleTrack track(config.state_estimate, 2.0);
  const Eigen::Vector3d v(0, 0, -0.5);
  for (int k = 0; k < 40; ++k) {
    const double t = 0.05 * k;
    if (k == 0) {  // the first reading before the first state: refused by both
      stage.addVehicleState(moving(t, Eigen::Vector3d(0, 0, 3), v));
      track.add(moving(t, Eigen::Vector3d(0, 0, 3), v));
      EXPECT_EQ(stage.addRange(t - 0.02, 3.0), deckland::RangeReject::kNoState);
      continue;
    }
    const deckland::VehicleState s = moving(t, Eigen::Vector3d(0, 0, 3), v);
    stage.addVehicleState(s);
    track.add(s);
    const double range_m = s.position_w.z() - 0.2 * std::sin(t);
    const auto at = track.at(t - 0.02);
    EXPECT_EQ(stage.addRange(t - 0.02, range_m), filter.update(t - 0.02, range_m, &*at));
    const deckland::RangeEstimate a = stage.estimateAt(t);
    const deckland::RangeEstimate b = filter.estimate(t, track.history());
    EXPECT_EQ(a.valid, b.valid);
    EXPECT_DOUBLE_EQ(a.height_m, b.height_m);
  }
  // With compensation and no state at the capture, a reading is refused.
  deckland::RangeStage empty(config, 2.0);
  EXPECT_EQ(empty.addRange(0.0, 2.0), deckland::RangeReject::kNoState);
}

TEST(VehicleTrack, CoversFromItsOldestStateToShortlyAfterItsNewest) {
  deckland::VehicleTrack track(deckland::StateSmootherConfig{}, 1.0);
  EXPECT_FALSE(track.covers(0.0));
  for (int k = 0; k <= 30; ++k) {
    track.add(moving(0.1 * k, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
  }
  EXPECT_FALSE(track.covers(1.5));  // dropped: more than 1 s before the newest
  EXPECT_TRUE(track.covers(2.5));
  EXPECT_TRUE(track.covers(3.05));
  EXPECT_FALSE(track.covers(3.2));
  EXPECT_FALSE(track.covers(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(deckland::toString(deckland::StateReject::kOutOfOrder), "older than the newest state");
}
