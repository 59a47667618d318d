#pragma once
/// \file
/// \brief The one place where ROS messages become libdeckland types and back (free functions).
///
/// Conventions (REP-103/105): poses in the header's frame; nav_msgs/Odometry's twist is in its
/// child_frame_id (the body), as MAVROS publishes it, so it is rotated into the world here; times
/// become seconds (`toSeconds`), the one clock of the library.

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Range.h>
#include <visualization_msgs/Marker.h>

#include <cstdint>
#include <vector>

#include <string>

#include "deckland/perception/camera_model.h"
#include "deckland/image.h"
#include "deckland/LandingStatus.h"
#include "deckland/RelativeHeight.h"
#include "deckland/types.h"

namespace deckland_ros {

double toSeconds(const ros::Time& t);
ros::Time toRosTime(double seconds);

/// The image as an 8-bit gray view: mono8 is used in place (no copy), rgb8/bgr8 are converted
/// into `storage`; the view is valid while the message and `storage` live. Encodings mono8, rgb8,
/// bgr8 (and rgba8/bgra8); anything else, or a message whose size does not match its step and
/// encoding, returns false with `error` naming it.
bool toGray(const sensor_msgs::Image& msg, std::vector<std::uint8_t>& storage,
            deckland::GrayImageView* view, std::string* error);

/// CameraInfo to the library's camera model (K and plumb_bob D). An all-zero or missing K, an
/// empty image size or another distortion model returns false with `error` saying which.
bool fromMsg(const sensor_msgs::CameraInfo& msg, deckland::CameraModel* camera, std::string* error);

/// The camera model as a CameraInfo (K, plumb_bob D, R = I, P = [K | 0]) in `frame`.
sensor_msgs::CameraInfo toMsg(const deckland::CameraModel& camera, const std::string& frame);

/// A rangefinder reading as it came on the wire (before any validity check).
struct RangeReading {
  double stamp_s = 0.0;
  double range_m = 0.0;
  double min_range_m = 0.0;
  double max_range_m = 0.0;
};
RangeReading fromMsg(const sensor_msgs::Range& msg);
/// Inverse of fromMsg(Range): an ultrasonic reading in `frame` (x along the beam), full cone angle
/// `field_of_view_rad`.
sensor_msgs::Range toMsg(const RangeReading& reading, const std::string& frame,
                         double field_of_view_rad);

/// An 8-bit gray image as a mono8 message (copied) stamped `stamp_s` in `frame`.
sensor_msgs::Image toMsg(const deckland::GrayImageView& image, double stamp_s,
                         const std::string& frame);

/// The autopilot's local pose and velocity. The twist is in `child_frame_id` (body) per the
/// nav_msgs/Odometry convention and is rotated into the world frame.
deckland::VehicleState fromMsg(const nav_msgs::Odometry& msg);
/// Inverse of fromMsg(Odometry): pose in `world_frame`, twist rotated into `base_frame`.
nav_msgs::Odometry toMsg(const deckland::VehicleState& state, const std::string& world_frame,
                         const std::string& base_frame);

/// The vehicle's pose from a tf2 lookup of world -> base (`wTb`: the header's frame is the world,
/// the child the body): position and attitude, stamped with the transform's stamp (the time asked
/// of the lookup). tf carries no velocity: `velocity_w` (m/s, world frame) is taken as given.
/// Inverse, for the pose: toTransform(VehicleState).
deckland::VehicleState fromTransform(const geometry_msgs::TransformStamped& wTb,
                                     const Eigen::Vector3d& velocity_w = Eigen::Vector3d::Zero());
/// The vehicle's pose as the transform `world_frame` -> `base_frame` stamped with its time.
geometry_msgs::TransformStamped toTransform(const deckland::VehicleState& state,
                                            const std::string& world_frame,
                                            const std::string& base_frame);

/// cMp with its covariance, in the camera optical frame `camera_frame`. The covariance order is
/// ROS's (x, y, z, rotation about x, y, z), which for small errors is deckland's [t; theta-u].
geometry_msgs::PoseWithCovarianceStamped toMsg(const deckland::PadEstimate& est,
                                               const std::string& camera_frame);
/// Inverse of toMsg(PadEstimate) for the pose, stamp and covariance (found = true, reliable as
/// given, since the message does not carry it).
deckland::PadEstimate fromMsg(const geometry_msgs::PoseWithCovarianceStamped& msg, bool reliable);

deckland::RelativeHeight toMsg(const deckland::RangeEstimate& est, const std::string& frame);
deckland::RangeEstimate fromMsg(const deckland::RelativeHeight& msg);

/// The position/yaw setpoint for MAVROS's setpoint_position/local, in `world_frame`.
geometry_msgs::PoseStamped toPoseMsg(const deckland::Setpoint& sp, const std::string& world_frame);
/// The setpoint's velocity feed-forward (zero when it has none), in `world_frame`.
geometry_msgs::TwistStamped toTwistMsg(const deckland::Setpoint& sp,
                                       const std::string& world_frame);

/// The landing state for rviz: a TEXT_VIEW_FACING marker in `base_frame`, `above_m` metres over
/// its origin (frame-locked, stamp zero: drawn with the latest base_link pose), text of three
/// lines: the state's name, the relative height ("h 1.23 m", "h --" when `height` is null, not
/// valid or stale) and the abort count, plus "no odometry" when the node is not steering. White;
/// amber while ascending or after giving up; green in the final landing state.
visualization_msgs::Marker toMarker(const deckland::LandingStatus& status,
                                    const deckland::RangeEstimate* height, bool steering,
                                    const std::string& base_frame, double above_m);

}  // namespace deckland_ros
