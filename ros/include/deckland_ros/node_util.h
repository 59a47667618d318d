#pragma once
/// \file
/// \brief What every deckland node shares: strict parameters and a gate on message time stamps.

#include <ros/node_handle.h>
#include <ros/transport_hints.h>
#include <ros/time.h>

#include <cstdint>
#include <stdexcept>
#include <string>

namespace deckland_ros {

/// A node that cannot start: a missing or bad parameter, named.
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Required parameter `name` of `nh` (private handle: `~name`). Throws ParameterError naming it.
std::string requiredString(const ros::NodeHandle& nh, const std::string& name,
                           const std::string& expected);
/// Optional parameters with a default; a value of the wrong type is refused, not ignored.
std::string optionalString(const ros::NodeHandle& nh, const std::string& name,
                           const std::string& default_value);
double optionalDouble(const ros::NodeHandle& nh, const std::string& name, double default_value,
                      double min_value, double max_value);
int optionalInt(const ros::NodeHandle& nh, const std::string& name, int default_value,
                int min_value, int max_value);
bool optionalBool(const ros::NodeHandle& nh, const std::string& name, bool default_value);
/// A file path parameter: the file must exist (ParameterError otherwise).
std::string requiredFile(const ros::NodeHandle& nh, const std::string& name,
                         const std::string& expected);

/// \brief Drops messages whose stamps cannot be trusted, and counts them.
///
/// A stamp is refused, in this order of checks, when it is zero (counted out of order), more than
/// `max_age_s` in the past (too old), more than `max_future_s` ahead of the node's clock (in the
/// future), or older than the previous accepted one (out of order).
class StampGate {
 public:
  StampGate(double max_age_s, double max_future_s)
      : max_age_s_(max_age_s), max_future_s_(max_future_s) {}
  /// true: use the message. `reason` says why not.
  bool accept(const ros::Time& stamp, const ros::Time& now, std::string* reason);
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t tooOld() const { return too_old_; }
  std::uint64_t inFuture() const { return in_future_; }
  std::uint64_t outOfOrder() const { return out_of_order_; }
  std::uint64_t rejected() const { return too_old_ + in_future_ + out_of_order_; }
  /// Let through a recent stamp older than the previous one (for a consumer that re-orders
  /// them itself and counts what it cannot, e.g. deckland::CompensatedRangeFilter).
  void allowOutOfOrder(bool allow) { allow_out_of_order_ = allow; }

 private:
  double max_age_s_;
  double max_future_s_;
  bool allow_out_of_order_ = false;
  ros::Time last_;
  std::uint64_t accepted_ = 0, too_old_ = 0, in_future_ = 0, out_of_order_ = 0;
};

/// Transport hints of the control loop's small, frequent messages (odometry, range, IMU, thrust,
/// setpoints): TCP_NODELAY, so that Nagle's algorithm does not hold a message back behind the
/// next (under load such delays made IMU samples older than touchdown.max_imu_age_s).
inline ros::TransportHints noDelay() { return ros::TransportHints().tcpNoDelay(); }

}  // namespace deckland_ros
