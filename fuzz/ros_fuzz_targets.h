#pragma once
/// \file
/// \brief The fuzz target over the ROS message conversions (deckland_ros/sensor_conversions.h):
/// serialised message bytes, deserialised as roscpp does, then converted with the checks a node
/// applies to a message off the wire. Shared by the libFuzzer program deckland_fuzz_ros_messages
/// and by test/RosFuzzRegressionTest.cpp, which replays the seeds and every saved input.
///
/// An input is a selector byte (modulo the number of message types: sensor_msgs/Image,
/// CameraInfo, Range, nav_msgs/Odometry, geometry_msgs/PoseWithCovarianceStamped, sensor_msgs/Imu,
/// in that order) followed by the serialised message. A message the bytes do not hold (too
/// short, or an array claiming more elements than bytes remain) is refused at deserialisation;
/// one that deserialises is converted, and what a conversion accepts must hold its documented
/// invariants (sizes within the data, unit quaternions, finite numbers). Anything else aborts.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace deckland::fuzz {

/// The message types of the selector byte, in order.
enum class RosMessage : std::uint8_t {
  kImage,
  kCameraInfo,
  kRange,
  kOdometry,
  kPoseWithCovariance,
  kImu,
  kCount
};

void rosMessages(const std::uint8_t* data, std::size_t size);

/// The seeds of the corpus: a few valid messages of each type, serialised with roscpp and
/// prefixed with their selector byte, and the malformed ones the nodes met (the image whose
/// width * channels wraps in 32 bits, zero quaternions), each with a file name.
std::vector<std::pair<std::string, std::vector<std::uint8_t>>> rosMessageSeeds();

}  // namespace deckland::fuzz
