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
/// A stamp is refused, in this order of checks, when it is
///  - zero (ros::Time(0): the publisher did not stamp it): counted as zero;
///  - more than `max_age_s` before the node's clock (too old);
///  - more than `max_future_s` after the node's clock (in the future);
///  - older than the newest accepted stamp by more than the reorder tolerance (out of order; the
///    tolerance is 0 by default: any older stamp is refused; setReorderTolerance() widens it and
///    allowOutOfOrder(true) lets through any stamp that passed the age check).
///
/// The newest stamp the order is judged against never runs ahead of the node's clock: an
/// accepted stamp in the future (within `max_future_s`) is remembered as the clock's time, so
/// that one publisher a little ahead, or a forged stamp, cannot make the messages that follow,
/// stamped by the clock, look older than it. And when the node's clock goes back (a bag played
/// again, a simulator restarted: the newest stamp is more than `max_future_s` ahead of it), the
/// order starts anew from the next message (counted in clockResets()).
class StampGate {
 public:
  StampGate(double max_age_s, double max_future_s)
      : max_age_s_(max_age_s), max_future_s_(max_future_s) {}
  /// true: use the message. `reason` says why not.
  bool accept(const ros::Time& stamp, const ros::Time& now, std::string* reason);
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t zero() const { return zero_; }
  std::uint64_t tooOld() const { return too_old_; }
  std::uint64_t inFuture() const { return in_future_; }
  std::uint64_t outOfOrder() const { return out_of_order_; }
  std::uint64_t rejected() const { return zero_ + too_old_ + in_future_ + out_of_order_; }
  /// Times the order started anew because the node's clock went back.
  std::uint64_t clockResets() const { return clock_resets_; }
  /// Let through a recent stamp older than the newest one (for a consumer that re-orders
  /// them itself and counts what it cannot, e.g. deckland::CompensatedRangeFilter).
  void allowOutOfOrder(bool allow) { allow_out_of_order_ = allow; }
  /// Let through a stamp up to `seconds` older than the newest one (two cameras, or a driver
  /// that delivers frames a little out of order). 0 (the default): none.
  void setReorderTolerance(double seconds) { reorder_tolerance_s_ = seconds; }
  /// The newest stamp accepted (clamped to the clock at its arrival); zero before the first.
  const ros::Time& newest() const { return newest_; }

 private:
  double max_age_s_;
  double max_future_s_;
  double reorder_tolerance_s_ = 0.0;
  bool allow_out_of_order_ = false;
  ros::Time newest_;
  std::uint64_t accepted_ = 0, zero_ = 0, too_old_ = 0, in_future_ = 0, out_of_order_ = 0,
                clock_resets_ = 0;
};

/// Transport hints of the control loop's small, frequent messages (odometry, range, IMU, thrust,
/// setpoints): TCP_NODELAY, so that Nagle's algorithm does not hold a message back behind the
/// next (under load such delays made IMU samples older than touchdown.max_imu_age_s).
inline ros::TransportHints noDelay() { return ros::TransportHints().tcpNoDelay(); }

}  // namespace deckland_ros
