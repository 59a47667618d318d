#pragma once
/// \file
/// \brief The one place where ROS messages become libdeckland types and back (free functions).
///
/// The standard messages (images, camera_info, range, odometry, tf, IMU, the pad pose), with the
/// checks of a message off the wire, are in deckland_ros/sensor_conversions.h, included here;
/// this header adds deckland's own messages, the setpoints and the rviz marker.

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <visualization_msgs/Marker.h>

#include <string>

#include "deckland/LandingStatus.h"
#include "deckland/RelativeHeight.h"
#include "deckland/types.h"
#include "deckland_ros/sensor_conversions.h"

namespace deckland_ros {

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
