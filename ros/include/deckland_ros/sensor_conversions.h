#pragma once
/// \file
/// \brief ROS's standard messages (sensor_msgs, nav_msgs, geometry_msgs) to libdeckland types and
/// back, with the checks a message off the wire needs before anything acts on it.
///
/// No deckland message is used here (deckland_ros/conversions.h adds those): the fuzz target of
/// fuzz/ros_fuzz_targets.cpp builds this file alone. Conventions (REP-103/105): poses in the
/// header's frame; nav_msgs/Odometry's twist is in its child_frame_id (the body), as MAVROS
/// publishes it, so it is rotated into the world here; times become seconds (`toSeconds`).
///
/// The checked conversions (a `bool` result with an `error` and, where it helps a node count its
/// refusals, a problem code) refuse what cannot be trusted: image sizes are computed in 64 bits
/// and held against the data; every number read must be finite; a quaternion must be unit within
/// kQuaternionNormTolerance (normalised then), zero, NaN, Inf or far from unit is refused. The
/// unchecked conversions of earlier (returning the value) are kept for trusted sources.

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

#include "deckland/image.h"
#include "deckland/perception/camera_model.h"
#include "deckland/types.h"

namespace deckland_ros {

double toSeconds(const ros::Time& t);
ros::Time toRosTime(double seconds);

// --- images ------------------------------------------------------------------------------------

/// The largest image side accepted, px (a 32k camera is far beyond what perception needs).
constexpr std::uint32_t kMaxImageSidePx = 16384;
/// The largest image accepted, px (64 Mpx).
constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 26;

/// Why an image was refused (kNone: it was not).
enum class ImageProblem {
  kNone,
  kEncoding,      ///< not mono8, rgb8, bgr8, rgba8 or bgra8
  kEmpty,         ///< width or height zero
  kTooLarge,      ///< a side over kMaxImageSidePx, more than kMaxImagePixels, or a step over 2 GiB
  kStepTooShort,  ///< step < width * bytes per pixel
  kTruncated,     ///< data shorter than step * height
};
/// A short name of the problem ("encoding", "empty", "too large", "step too short", "truncated").
const char* toString(ImageProblem problem);

/// The checks of toGray() alone: kNone, or the problem with `error` saying what (sizes in the
/// message's own numbers). All products are computed in 64 bits.
ImageProblem checkImage(const sensor_msgs::Image& msg, std::string* error);

/// The image as an 8-bit gray view: mono8 is used in place (no copy), rgb8/bgr8 (and
/// rgba8/bgra8) are converted into `storage`; the view is valid while the message and `storage`
/// live. An image checkImage() refuses returns false with `error` naming the problem, and
/// `problem` (if given) set to it.
bool toGray(const sensor_msgs::Image& msg, std::vector<std::uint8_t>& storage,
            deckland::GrayImageView* view, std::string* error, ImageProblem* problem = nullptr);

/// An 8-bit gray image as a mono8 message (copied) stamped `stamp_s` in `frame`.
sensor_msgs::Image toMsg(const deckland::GrayImageView& image, double stamp_s,
                         const std::string& frame);

// --- camera_info -------------------------------------------------------------------------------

/// CameraInfo of a raw (distorted) image to the library's camera model: K and plumb_bob D (empty
/// D: none). Refused with `error` saying which: an all-zero, non-finite or non-positive K, an
/// empty or oversized image size, a D of the wrong length or not finite, and a distortion model
/// other than plumb_bob (for `equidistant`, the fisheye model, the error says what to do:
/// rectify with image_proc and use image_rect with rectifiedFromMsg()).
bool fromMsg(const sensor_msgs::CameraInfo& msg, deckland::CameraModel* camera, std::string* error);

/// CameraInfo of the rectified image (image_proc's image_rect, which shares the raw image's
/// camera_info): the intrinsics are P's left 3x3 (fx P[0], cx P[2], fy P[5], cy P[6]), the
/// distortion zero whatever model and D say, since the image is already undistorted. A P of
/// zeros (an uncalibrated camera) is refused; a camera_info with P unset but K set is refused too
/// (a rectified image needs P).
bool rectifiedFromMsg(const sensor_msgs::CameraInfo& msg, deckland::CameraModel* camera,
                      std::string* error);

/// The camera model as a CameraInfo (K, plumb_bob D, R = I, P = [K | 0]) in `frame`.
sensor_msgs::CameraInfo toMsg(const deckland::CameraModel& camera, const std::string& frame);

// --- range -------------------------------------------------------------------------------------

/// A rangefinder reading as it came on the wire (before any validity check).
struct RangeReading {
  double stamp_s = 0.0;
  double range_m = 0.0;
  double min_range_m = 0.0;
  double max_range_m = 0.0;
};
RangeReading fromMsg(const sensor_msgs::Range& msg);
/// The reading, or false when its limits cannot be used: min_range or max_range not finite,
/// negative or min >= max. The range itself is passed as it came (NaN and +-Inf are what
/// REP-117 uses for "no reading", "too close" and "too far"; the range filter counts them).
bool fromMsg(const sensor_msgs::Range& msg, RangeReading* reading, std::string* error);
/// Inverse of fromMsg(Range): an ultrasonic reading in `frame` (x along the beam), full cone angle
/// `field_of_view_rad`.
sensor_msgs::Range toMsg(const RangeReading& reading, const std::string& frame,
                         double field_of_view_rad);

// --- quaternions -------------------------------------------------------------------------------

/// A quaternion whose norm differs from 1 by less than this is normalised; beyond it, refused.
constexpr double kQuaternionNormTolerance = 1e-3;

enum class QuaternionProblem {
  kNone,
  kNotFinite,  ///< a NaN or Inf component
  kZero,       ///< all components (near) zero: the "unset" quaternion of a default message
  kNotUnit,    ///< |norm - 1| >= kQuaternionNormTolerance
};
const char* toString(QuaternionProblem problem);

/// `q` as a unit quaternion (normalised when within the tolerance), or the problem with `error`
/// saying what (the norm).
QuaternionProblem toUnitQuaternion(const geometry_msgs::Quaternion& q, Eigen::Quaterniond* out,
                                   std::string* error);

// --- vehicle state -----------------------------------------------------------------------------

/// The autopilot's local pose and velocity. The twist is in `child_frame_id` (body) per the
/// nav_msgs/Odometry convention and is rotated into the world frame. Unchecked (a zero quaternion
/// gives a zero rotation): wire input goes through the checked overload below.
deckland::VehicleState fromMsg(const nav_msgs::Odometry& msg);
/// Checked: false, with `error`, for a quaternion toUnitQuaternion() refuses or a position or
/// velocity that is not finite (`problem`, if given, is the quaternion's, kNone otherwise).
bool fromMsg(const nav_msgs::Odometry& msg, deckland::VehicleState* state, std::string* error,
             QuaternionProblem* problem = nullptr);
/// Inverse of fromMsg(Odometry): pose in `world_frame`, twist rotated into `base_frame`.
nav_msgs::Odometry toMsg(const deckland::VehicleState& state, const std::string& world_frame,
                         const std::string& base_frame);

/// The vehicle's pose from a tf2 lookup of world -> base (`wTb`: the header's frame is the world,
/// the child the body): position and attitude, stamped with the transform's stamp (the time asked
/// of the lookup). tf carries no velocity: `velocity_w` (m/s, world frame) is taken as given.
/// Inverse, for the pose: toTransform(VehicleState). Unchecked, as fromMsg(Odometry).
deckland::VehicleState fromTransform(const geometry_msgs::TransformStamped& wTb,
                                     const Eigen::Vector3d& velocity_w = Eigen::Vector3d::Zero());
/// Checked: false, with `error`, for a bad rotation, a translation or `velocity_w` not finite.
bool fromTransform(const geometry_msgs::TransformStamped& wTb, const Eigen::Vector3d& velocity_w,
                   deckland::VehicleState* state, std::string* error,
                   QuaternionProblem* problem = nullptr);
/// The vehicle's pose as the transform `world_frame` -> `base_frame` stamped with its time.
geometry_msgs::TransformStamped toTransform(const deckland::VehicleState& state,
                                            const std::string& world_frame,
                                            const std::string& base_frame);

/// An IMU sample in the body frame (REP-145: an orientation covariance whose first element is
/// -1 means "no orientation"; the same for the other two fields).
struct ImuReading {
  double stamp_s = 0.0;
  bool has_orientation = false;
  Eigen::Quaterniond q_wb = Eigen::Quaterniond::Identity();  ///< when has_orientation
  bool has_angular_velocity = false;
  Eigen::Vector3d angular_velocity_b = Eigen::Vector3d::Zero();  ///< rad/s
  bool has_linear_acceleration = false;
  /// The specific force (m/s^2, body frame), what an accelerometer measures.
  Eigen::Vector3d linear_acceleration_b = Eigen::Vector3d::Zero();
};
/// Checked: false, with `error`, for a field present (per REP-145) and not finite, or an
/// orientation present and refused by toUnitQuaternion().
bool fromMsg(const sensor_msgs::Imu& msg, ImuReading* reading, std::string* error,
             QuaternionProblem* problem = nullptr);

// --- pad pose ----------------------------------------------------------------------------------

/// cMp with its covariance, in the camera optical frame `camera_frame`. The covariance order is
/// ROS's (x, y, z, rotation about x, y, z), which for small errors is deckland's [t; theta-u].
geometry_msgs::PoseWithCovarianceStamped toMsg(const deckland::PadEstimate& est,
                                               const std::string& camera_frame);
/// Inverse of toMsg(PadEstimate) for the pose, stamp and covariance (found = true, reliable as
/// given, since the message does not carry it). Unchecked.
deckland::PadEstimate fromMsg(const geometry_msgs::PoseWithCovarianceStamped& msg, bool reliable);
/// Checked: false, with `error`, for a quaternion toUnitQuaternion() refuses, a position that is
/// not finite, or a covariance with a non-finite entry or a negative diagonal.
bool fromMsg(const geometry_msgs::PoseWithCovarianceStamped& msg, bool reliable,
             deckland::PadEstimate* est, std::string* error, QuaternionProblem* problem = nullptr);

}  // namespace deckland_ros
