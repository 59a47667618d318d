#include "deckland_ros/node_util.h"

#include <fstream>

namespace deckland_ros {
namespace {
std::string full(const ros::NodeHandle& nh, const std::string& name) {
  return nh.resolveName(name);
}
}  // namespace

std::string requiredString(const ros::NodeHandle& nh, const std::string& name,
                           const std::string& expected) {
  std::string v;
  if (!nh.hasParam(name)) {
    throw ParameterError("missing parameter " + full(nh, name) + " (expected " + expected + ")");
  }
  if (!nh.getParam(name, v) || v.empty()) {
    throw ParameterError("parameter " + full(nh, name) + ": expected " + expected);
  }
  return v;
}

std::string optionalString(const ros::NodeHandle& nh, const std::string& name,
                           const std::string& default_value) {
  if (!nh.hasParam(name)) return default_value;
  std::string v;
  if (!nh.getParam(name, v))
    throw ParameterError("parameter " + full(nh, name) + ": expected a string");
  return v;
}

double optionalDouble(const ros::NodeHandle& nh, const std::string& name, double default_value,
                      double min_value, double max_value) {
  if (!nh.hasParam(name)) return default_value;
  double v = 0.0;
  if (!nh.getParam(name, v)) {
    int i = 0;
    if (!nh.getParam(name, i))
      throw ParameterError("parameter " + full(nh, name) + ": expected a number");
    v = i;
  }
  if (!(v >= min_value && v <= max_value)) {
    throw ParameterError("parameter " + full(nh, name) + " = " + std::to_string(v) +
                         ": expected a value in [" + std::to_string(min_value) + ", " +
                         std::to_string(max_value) + "]");
  }
  return v;
}

int optionalInt(const ros::NodeHandle& nh, const std::string& name, int default_value,
                int min_value, int max_value) {
  if (!nh.hasParam(name)) return default_value;
  int v = 0;
  if (!nh.getParam(name, v))
    throw ParameterError("parameter " + full(nh, name) + ": expected an integer");
  if (v < min_value || v > max_value) {
    throw ParameterError("parameter " + full(nh, name) + " = " + std::to_string(v) +
                         ": expected an integer in [" + std::to_string(min_value) + ", " +
                         std::to_string(max_value) + "]");
  }
  return v;
}

bool optionalBool(const ros::NodeHandle& nh, const std::string& name, bool default_value) {
  if (!nh.hasParam(name)) return default_value;
  bool v = false;
  if (!nh.getParam(name, v))
    throw ParameterError("parameter " + full(nh, name) + ": expected true or false");
  return v;
}

std::string requiredFile(const ros::NodeHandle& nh, const std::string& name,
                         const std::string& expected) {
  const std::string path = requiredString(nh, name, expected);
  if (!std::ifstream(path)) {
    throw ParameterError("parameter " + full(nh, name) + ": cannot open '" + path + "'");
  }
  return path;
}

bool StampGate::accept(const ros::Time& stamp, const ros::Time& now, std::string* reason) {
  // Age first: a message from the past is "too old" whatever came before it; "out of order" is
  // left for a recent message that overtook another one.
  if (stamp.isZero()) {
    ++zero_;
    *reason = "zero time stamp (the publisher did not stamp the message)";
    return false;
  }
  const double age = now.toSec() - stamp.toSec();  // in doubles: no ros::Duration overflow
  if (age > max_age_s_) {
    ++too_old_;
    *reason = "from the past (" + std::to_string(age) + " s old, at most " +
              std::to_string(max_age_s_) + " s)";
    return false;
  }
  if (-age > max_future_s_) {
    ++in_future_;
    *reason = "from the future (" + std::to_string(-age) + " s ahead of the clock, at most " +
              std::to_string(max_future_s_) + " s)";
    return false;
  }
  if (!newest_.isZero() && newest_.toSec() - now.toSec() > max_future_s_) {
    ++clock_resets_;  // the clock went back: what came before says nothing of the order now
    newest_ = ros::Time();
  }
  if (!newest_.isZero() && stamp < newest_ && !allow_out_of_order_) {
    const double behind = newest_.toSec() - stamp.toSec();
    if (behind > reorder_tolerance_s_) {
      ++out_of_order_;
      *reason = "out of order (" + std::to_string(behind) + " s older than the newest)";
      return false;
    }
  }
  const ros::Time clamped = stamp > now ? now : stamp;
  if (clamped > newest_) newest_ = clamped;
  ++accepted_;
  return true;
}

}  // namespace deckland_ros
