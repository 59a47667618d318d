// The landing node's side of MAVROS without a master: the flight-mode gate and the setpoint as
// mavros_msgs/PositionTarget.
#include <gtest/gtest.h>

#include "deckland_ros/mavros_link.h"
#include "deckland_ros/offboard_gate.h"

using deckland_ros::Authority;
using deckland_ros::AutopilotStatus;
using deckland_ros::OffboardGate;

namespace {
AutopilotStatus status(double t, const std::string& mode, bool armed) {
  AutopilotStatus s;
  s.stamp_s = t;
  s.connected = true;
  s.armed = armed;
  s.mode = mode;
  return s;
}
}  // namespace

TEST(OffboardGate, CommandsOnlyInOffboardAndArmed) {
  OffboardGate gate(3.0);
  EXPECT_EQ(gate.update(0.0), Authority::kWaiting);
  EXPECT_EQ(gate.why(), "no autopilot state yet (mavros_state)");
  gate.setStatus(status(1.0, "POSCTL", true));
  EXPECT_EQ(gate.update(1.0), Authority::kWaiting);
  EXPECT_EQ(gate.why(), "the autopilot is in POSCTL, not OFFBOARD");
  gate.setStatus(status(2.0, "OFFBOARD", false));
  EXPECT_EQ(gate.update(2.0), Authority::kWaiting);
  EXPECT_EQ(gate.why(), "the autopilot is not armed");
  gate.setStatus(status(3.0, "OFFBOARD", true));
  EXPECT_EQ(gate.update(3.0), Authority::kCommanding);
  EXPECT_FALSE(gate.resumed());  // the first entry is a start, not a resumption
  EXPECT_EQ(gate.why(), "");
}

TEST(OffboardGate, APilotsTakeoverPausesAndTheNextEntryResumes) {
  OffboardGate gate(3.0);
  gate.setStatus(status(0.0, "OFFBOARD", true));
  ASSERT_EQ(gate.update(0.0), Authority::kCommanding);
  gate.setStatus(status(1.0, "POSCTL", true));
  EXPECT_EQ(gate.update(1.0), Authority::kPaused);
  EXPECT_EQ(gate.update(1.5), Authority::kPaused);
  gate.setStatus(status(2.0, "OFFBOARD", true));
  EXPECT_EQ(gate.update(2.0), Authority::kCommanding);
  EXPECT_TRUE(gate.resumed());
  EXPECT_EQ(gate.update(2.1), Authority::kCommanding);
  EXPECT_FALSE(gate.resumed());  // only the first step back
}

TEST(OffboardGate, AStaleStateOrALostLinkPauses) {
  OffboardGate gate(3.0);
  gate.setStatus(status(0.0, "OFFBOARD", true));
  ASSERT_EQ(gate.update(0.5), Authority::kCommanding);
  EXPECT_EQ(gate.update(3.5), Authority::kPaused);  // no state for over 3 s
  EXPECT_EQ(gate.why(), "the autopilot state is older than its timeout (MAVROS link lost?)");
  AutopilotStatus lost = status(4.0, "OFFBOARD", true);
  lost.connected = false;
  gate.setStatus(lost);
  EXPECT_EQ(gate.update(4.0), Authority::kPaused);
  EXPECT_EQ(gate.why(), "MAVROS is not connected to the autopilot");
}

TEST(PositionTarget, CarriesPositionVelocityAndYawInTheLocalFrame) {
  deckland::Setpoint sp;
  sp.position_w = Eigen::Vector3d(1.0, 2.0, 3.0);
  sp.yaw_rad = 0.5;
  sp.has_velocity_ff = true;
  sp.velocity_ff_w = Eigen::Vector3d(0.1, -0.2, -0.3);
  const mavros_msgs::PositionTarget m = deckland_ros::toPositionTarget(sp, ros::Time(42.0));
  EXPECT_EQ(m.header.stamp, ros::Time(42.0));
  EXPECT_EQ(m.coordinate_frame, mavros_msgs::PositionTarget::FRAME_LOCAL_NED);
  // Accelerations and the yaw rate ignored; position, velocity and yaw used.
  EXPECT_EQ(m.type_mask, 64 | 128 | 256 | 2048);
  EXPECT_DOUBLE_EQ(m.position.z, 3.0);
  EXPECT_DOUBLE_EQ(m.velocity.x, 0.1);
  EXPECT_DOUBLE_EQ(m.velocity.z, -0.3);
  EXPECT_FLOAT_EQ(m.yaw, 0.5f);
  sp.has_velocity_ff = false;  // no feed-forward: zero velocity, still used (a hold)
  EXPECT_DOUBLE_EQ(deckland_ros::toPositionTarget(sp, ros::Time(1.0)).velocity.x, 0.0);
}
