// mavros_msgs as the nodes are built against (MAVROS's own, or the wire-compatible subset of
// ros/mavros_msgs): the MD5 sums a ROS connection to MAVROS checks, the type names, and the
// constants the landing node uses.
//
// The expected sums are those of MAVROS's mavros_msgs 1.21.0 (the ros1 branch `master`; the same
// definitions since 1.5.0, when State got its present mode constants, so also Noetic's release
// 1.20.1). They were computed from MAVROS's own .msg and .srv files, not from ours, with Debian's
// genmsg 0.6.0 (the canonical text of each definition and its MD5, what gencpp writes into the
// headers):
//   import genmsg, genmsg.msg_loader as ml, genmsg.gentools as gt
//   ctx = genmsg.MsgContext.create_default()
//   spec = ml.load_msg_from_file(ctx, 'State.msg', 'mavros_msgs/State')  # load_srv_from_file
//   ml.load_depends(ctx, spec, {'std_msgs': [...], 'geometry_msgs': [...], 'mavros_msgs': [...]})
//   gt.compute_md5(ctx, spec)  # for a service also spec.request, spec.response
// and agree with the sums found in code generated from MAVROS's messages (rosserial, roslisp).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <mavros_msgs/CommandBool.h>
#include <mavros_msgs/CommandLong.h>
#include <mavros_msgs/LandingTarget.h>
#include <mavros_msgs/PositionTarget.h>
#include <mavros_msgs/SetMode.h>
#include <mavros_msgs/State.h>

namespace {

template <typename M>
std::string md5() {
  return ros::message_traits::MD5Sum<M>::value();
}
template <typename M>
std::string dataType() {
  return ros::message_traits::DataType<M>::value();
}
template <typename S>
std::string serviceMd5() {
  return ros::service_traits::MD5Sum<S>::value();
}

}  // namespace

TEST(MavrosMsgs, MessagesHaveMavrosSums) {
  EXPECT_EQ(md5<mavros_msgs::State>(), "65cd0a9fff993b062b91e354554ec7e9");
  EXPECT_EQ(md5<mavros_msgs::PositionTarget>(), "dedb0081aaf8cb20209737746bb49117");
  EXPECT_EQ(md5<mavros_msgs::LandingTarget>(), "76548ee08437914830bb7319d04d5490");
  EXPECT_EQ(dataType<mavros_msgs::State>(), "mavros_msgs/State");
  EXPECT_EQ(dataType<mavros_msgs::PositionTarget>(), "mavros_msgs/PositionTarget");
  EXPECT_EQ(dataType<mavros_msgs::LandingTarget>(), "mavros_msgs/LandingTarget");
}

TEST(MavrosMsgs, ServicesHaveMavrosSums) {
  EXPECT_EQ(serviceMd5<mavros_msgs::SetMode>(), "e4f18fa93379f9ff1780d270ce110203");
  EXPECT_EQ(md5<mavros_msgs::SetModeRequest>(), "d770431847cad3a8f50a81ec70ddf0e2");
  EXPECT_EQ(md5<mavros_msgs::SetModeResponse>(), "a70bfe6329ecf8f8d858daa6f3db7655");
  EXPECT_EQ(serviceMd5<mavros_msgs::CommandBool>(), "e09abbb4e5bae6b558e5010966eb6e9e");
  EXPECT_EQ(md5<mavros_msgs::CommandBoolRequest>(), "e431d687bf4b2c65fbd94b12ae0cb5d9");
  EXPECT_EQ(md5<mavros_msgs::CommandBoolResponse>(), "1cd894375e4e3d2861d2222772894fdb");
  EXPECT_EQ(serviceMd5<mavros_msgs::CommandLong>(), "eb9034afc87577c0a235d45b8f3437d2");
  EXPECT_EQ(md5<mavros_msgs::CommandLongRequest>(), "0ad16dd8ca2c8f209bfc6c32c71c0dd8");
  EXPECT_EQ(md5<mavros_msgs::CommandLongResponse>(), "1cd894375e4e3d2861d2222772894fdb");
  EXPECT_EQ(std::string(ros::service_traits::DataType<mavros_msgs::SetMode>::value()),
            "mavros_msgs/SetMode");
}

TEST(MavrosMsgs, ConstantsTheLandingNodeUses) {
  EXPECT_EQ(mavros_msgs::State::MODE_PX4_OFFBOARD, "OFFBOARD");
  EXPECT_EQ(mavros_msgs::State::MODE_PX4_LAND, "AUTO.LAND");
  EXPECT_EQ(mavros_msgs::State::MODE_PX4_LOITER, "AUTO.LOITER");
  EXPECT_EQ(mavros_msgs::PositionTarget::FRAME_LOCAL_NED, 1);
  EXPECT_EQ(mavros_msgs::PositionTarget::FRAME_BODY_NED, 8);
  EXPECT_EQ(mavros_msgs::PositionTarget::IGNORE_AFX, 64);
  EXPECT_EQ(mavros_msgs::PositionTarget::IGNORE_YAW, 1024);
  EXPECT_EQ(mavros_msgs::PositionTarget::IGNORE_YAW_RATE, 2048);
  EXPECT_EQ(mavros_msgs::LandingTarget::VISION_FIDUCIAL, 2);
  EXPECT_EQ(mavros_msgs::LandingTarget::LOCAL_NED, 2);
}

TEST(MavrosMsgs, PositionTargetRoundTrip) {
  mavros_msgs::PositionTarget sp;
  sp.header.frame_id = "map";
  sp.coordinate_frame = mavros_msgs::PositionTarget::FRAME_LOCAL_NED;
  sp.type_mask = mavros_msgs::PositionTarget::IGNORE_PX | mavros_msgs::PositionTarget::IGNORE_PY |
                 mavros_msgs::PositionTarget::IGNORE_PZ | mavros_msgs::PositionTarget::IGNORE_AFX |
                 mavros_msgs::PositionTarget::IGNORE_AFY | mavros_msgs::PositionTarget::IGNORE_AFZ |
                 mavros_msgs::PositionTarget::IGNORE_YAW;
  sp.velocity.z = -0.3;
  sp.yaw_rate = 0.1F;
  // header (4 + 8 + 4 + 3) + frame 1 + mask 2 + 3 x 3 doubles + 2 floats.
  EXPECT_EQ(ros::serialization::serializationLength(sp), 19U + 1U + 2U + 72U + 8U);
  std::vector<uint8_t> buffer(ros::serialization::serializationLength(sp));
  ros::serialization::OStream out(buffer.data(), static_cast<uint32_t>(buffer.size()));
  ros::serialization::serialize(out, sp);
  mavros_msgs::PositionTarget back;
  ros::serialization::IStream in(buffer.data(), static_cast<uint32_t>(buffer.size()));
  ros::serialization::deserialize(in, back);
  EXPECT_EQ(back.type_mask, sp.type_mask);
  EXPECT_DOUBLE_EQ(back.velocity.z, -0.3);
  EXPECT_FLOAT_EQ(back.yaw_rate, 0.1F);
  EXPECT_EQ(back.header.frame_id, "map");
}
