#pragma once
// What the rostests share: waiting on events (never on a fixed sleep) and reading /diagnostics.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>
#include <sensor_msgs/Range.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>

namespace deckland_test {

/// Generous wall-time bound of every wait: a loaded machine is slow, never wrong. A wait that
/// runs into it is a failure of the test, not a result.
constexpr double kPatienceS = 60.0;

/// Stamps that went through the library's seconds (a double: about 0.2 us resolution today) come
/// back within a microsecond, not to the nanosecond.
inline bool sameStamp(const ros::Time& a, const ros::Time& b) {
  return std::abs((a - b).toSec()) < 1e-6;
}
inline bool notBefore(const ros::Time& a, const ros::Time& since) {
  return a >= since || sameStamp(a, since);
}

/// A downward HC-SR04's reading (ultrasound, 0.02-4 m), without its stamp and range.
inline sensor_msgs::Range ultrasoundRange() {
  sensor_msgs::Range r;
  r.header.frame_id = "rangefinder";
  r.radiation_type = sensor_msgs::Range::ULTRASOUND;
  r.min_range = 0.02f;
  r.max_range = 4.0f;
  return r;
}

/// Spins until `holds()` (true) or `timeout_s` of wall time pass (false). `each`, if given, runs
/// between polls (e.g. to keep publishing an input).
inline bool waitFor(const std::function<bool()>& holds, double timeout_s = kPatienceS,
                    const std::function<void()>& each = {}) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok()) {
    ros::spinOnce();
    if (holds()) return true;
    if (ros::WallTime::now() > end) return false;
    if (each) each();
    ros::WallDuration(0.01).sleep();
  }
  return false;
}

/// Until `pub` has a subscriber.
inline bool waitForSubscriber(const ros::Publisher& pub, double timeout_s = kPatienceS) {
  return waitFor([&] { return pub.getNumSubscribers() > 0; }, timeout_s);
}
/// Until `sub` is connected to a publisher.
inline bool waitForPublisher(const ros::Subscriber& sub, double timeout_s = kPatienceS) {
  return waitFor([&] { return sub.getNumPublishers() > 0; }, timeout_s);
}

/// One diagnostic_updater status as it was last published: level, message and its key/values.
struct Status {
  ros::Time published;  ///< header stamp of the DiagnosticArray it came in
  int level = 0;
  std::string message;
  std::map<std::string, std::string> values;
  /// values[key] as an integer (or -1 if absent or not an integer).
  long long count(const std::string& key) const {
    const auto it = values.find(key);
    if (it == values.end()) return -1;
    try {
      std::size_t used = 0;
      const long long v = std::stoll(it->second, &used);
      return used == it->second.size() ? v : -1;
    } catch (const std::exception&) {
      return -1;
    }
  }
  /// values[key] as a number (NaN if absent).
  double number(const std::string& key) const {
    const auto it = values.find(key);
    if (it == values.end()) return std::numeric_limits<double>::quiet_NaN();
    try {
      return std::stod(it->second);
    } catch (const std::exception&) {
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
};

/// Keeps the latest status of every name published on /diagnostics ("node: task").
class DiagnosticsListener {
 public:
  explicit DiagnosticsListener(ros::NodeHandle& nh)
      : sub_(nh.subscribe("/diagnostics", 50, &DiagnosticsListener::on, this)) {}

  std::optional<Status> latest(const std::string& name) const {
    const auto it = latest_.find(name);
    if (it == latest_.end()) return std::nullopt;
    return it->second;
  }

  /// Until the status `name` satisfies `holds`; returns that status (nullopt on timeout).
  std::optional<Status> waitFor(const std::string& name,
                                const std::function<bool(const Status&)>& holds,
                                double timeout_s = kPatienceS,
                                const std::function<void()>& each = {}) {
    std::optional<Status> found;
    deckland_test::waitFor(
        [&] {
          const auto s = latest(name);
          if (s && holds(*s)) found = s;
          return found.has_value();
        },
        timeout_s, each);
    return found;
  }

 private:
  void on(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
    for (const auto& st : msg->status) {
      Status s;
      s.published = msg->header.stamp;
      s.level = st.level;
      s.message = st.message;
      for (const auto& kv : st.values) s.values[kv.key] = kv.value;
      latest_[st.name] = s;
    }
  }

  ros::Subscriber sub_;
  std::map<std::string, Status> latest_;
};

}  // namespace deckland_test
