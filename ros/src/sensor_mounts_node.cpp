// sensor_mounts: the camera's and the rangefinder's mounting on base_link as static tf transforms,
// from parameters (Debian's ROS has no static_transform_publisher binary).
//   ~base_frame (base_link), ~mounts: a list of {frame, xyz: [x, y, z] (m), rpy: [roll, pitch, yaw]
//   (rad)}
// rpy is the fixed-axis roll-pitch-yaw of the child in base_link (R = Rz(yaw) Ry(pitch) Rx(roll)).
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <Eigen/Geometry>
#include <iostream>

#include "deckland_ros/node_util.h"

namespace deckland_ros {
namespace {

double number(XmlRpc::XmlRpcValue& v, const std::string& where) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
  throw ParameterError(where + ": expected a number");
}

Eigen::Vector3d triple(XmlRpc::XmlRpcValue& m, const std::string& key, const std::string& where) {
  if (!m.hasMember(key)) throw ParameterError(where + "." + key + ": missing (expected [a, b, c])");
  XmlRpc::XmlRpcValue& v = m[key];
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray || v.size() != 3) {
    throw ParameterError(where + "." + key + ": expected a list of 3 numbers");
  }
  return {number(v[0], where + "." + key), number(v[1], where + "." + key),
          number(v[2], where + "." + key)};
}

}  // namespace

class SensorMountsNode {
 public:
  explicit SensorMountsNode(ros::NodeHandle pnh) {
    const std::string base = optionalString(pnh, "base_frame", "base_link");
    XmlRpc::XmlRpcValue mounts;
    if (!pnh.getParam("mounts", mounts) || mounts.getType() != XmlRpc::XmlRpcValue::TypeArray) {
      throw ParameterError("parameter " + pnh.resolveName("mounts") +
                           ": expected a list of {frame, xyz, rpy}");
    }
    std::vector<geometry_msgs::TransformStamped> out;
    for (int i = 0; i < mounts.size(); ++i) {
      const std::string where = pnh.resolveName("mounts") + "[" + std::to_string(i) + "]";
      XmlRpc::XmlRpcValue& m = mounts[i];
      if (m.getType() != XmlRpc::XmlRpcValue::TypeStruct || !m.hasMember("frame") ||
          m["frame"].getType() != XmlRpc::XmlRpcValue::TypeString) {
        throw ParameterError(where + ": expected {frame: name, xyz: [..], rpy: [..]}");
      }
      const Eigen::Vector3d xyz = triple(m, "xyz", where), rpy = triple(m, "rpy", where);
      Eigen::Isometry3d bMs = Eigen::Isometry3d::Identity();
      bMs.translation() = xyz;
      bMs.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
      geometry_msgs::TransformStamped t = tf2::eigenToTransform(bMs);
      t.header.stamp = ros::Time::now();
      t.header.frame_id = base;
      t.child_frame_id = static_cast<std::string>(m["frame"]);
      out.push_back(t);
    }
    broadcaster_.sendTransform(out);
  }

 private:
  tf2_ros::StaticTransformBroadcaster broadcaster_;
};

}  // namespace deckland_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "sensor_mounts");
  try {
    deckland_ros::SensorMountsNode node(ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    // A node that cannot start says why on stderr (rosconsole may not be up yet) and exits 1.
    std::cerr << "sensor_mounts: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
