#include "deckland/estimation/touchdown_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "config/config_checks.h"
#include "config/landing_tables.h"
#include "deckland/input_error.h"

namespace deckland {

namespace {
void check(bool ok, const char* field, const std::string& expected) {
  detail::requireField(ok, "touchdown", field, expected);
}
std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}
}  // namespace

void TouchdownDetectorConfig::validate() const {
  detail::checkRanges(*this);
  // Higher, a press would end in the veto (the range disagreeing with the contact).
  check(press_max_height_m <= range_agree_m, "press_max_height_m", "a value up to range_agree_m");
}

std::string TouchdownEvidence::describe() const {
  std::string s;
  if (!imu_ok) {
    s = "accelerometer missing or stale";
  } else {
    s = spike ? "accelerometer spike " + fmt(peak_spike_mps2) + " m/s^2"
              : "no accelerometer spike (peak " + fmt(peak_spike_mps2) + " m/s^2)";
  }
  s += ", ";
  if (!thrust_ok) {
    s += "thrust missing or stale";
  } else {
    s += "thrust " + fmt(thrust_ratio) + " of hover" + (thrust_low ? " (weight on the deck)" : "");
  }
  return s;
}

const char* toString(TouchdownVerdict v) {
  switch (v) {
    case TouchdownVerdict::kNoContact:
      return "no_contact";
    case TouchdownVerdict::kContact:
      return "contact";
    case TouchdownVerdict::kDisagreement:
      return "disagreement";
    case TouchdownVerdict::kUnavailable:
      return "unavailable";
  }
  return "unknown";
}

TouchdownVerdict touchdownVerdict(const TouchdownEvidence& e, bool range_ok, double rel_height_m,
                                  const TouchdownDetectorConfig& c) {
  if (!e.available()) return TouchdownVerdict::kUnavailable;
  const bool height_ok = range_ok && std::isfinite(rel_height_m);
  // The state machine checks the cut height; contact needs only the range's agreement.
  if (e.contact()) {
    if (height_ok && rel_height_m <= c.range_agree_m) return TouchdownVerdict::kContact;
    return TouchdownVerdict::kDisagreement;
  }
  return TouchdownVerdict::kNoContact;
}

TouchdownDetector::TouchdownDetector(const TouchdownDetectorConfig& config) : config_(config) {
  config_.validate();
}

void TouchdownDetector::trim(std::deque<Sample>& q, double keep_s) {
  // Keep a margin of one window beyond the newest sample: evidence(now) may look back keep_s.
  while (q.size() > 1 && q.front().stamp_s < q.back().stamp_s - 2.0 * keep_s) q.pop_front();
}

bool TouchdownDetector::addImu(double stamp_s, const Eigen::Vector3d& f_b) {
  if (!std::isfinite(stamp_s) || !f_b.allFinite()) return false;
  if (!imu_.empty() && stamp_s < imu_.back().stamp_s) return false;
  imu_.push_back({stamp_s, std::abs(f_b.norm() - config_.gravity_mps2)});
  ++imu_count_;
  trim(imu_, std::max(config_.spike_hold_s, config_.max_imu_age_s));
  return true;
}

bool TouchdownDetector::addThrust(double stamp_s, double ratio) {
  if (!std::isfinite(stamp_s) || !std::isfinite(ratio) || ratio < 0.0 || ratio > 10.0) return false;
  if (!thrust_.empty() && stamp_s < thrust_.back().stamp_s) return false;
  thrust_.push_back({stamp_s, ratio});
  ++thrust_count_;
  trim(thrust_, std::max(config_.thrust_window_s, config_.max_thrust_age_s));
  return true;
}

TouchdownEvidence TouchdownDetector::evidence(double now_s) const {
  TouchdownEvidence e;
  e.wired = imu_count_ > 0 && thrust_count_ > 0;
  if (!std::isfinite(now_s)) return e;
  // Newest sample at or before now, and the ones in the windows before it.
  double newest_imu = -1e300, newest_thrust = -1e300;
  for (const Sample& s : imu_) {
    if (s.stamp_s > now_s) break;
    newest_imu = s.stamp_s;
    if (s.stamp_s >= now_s - config_.spike_hold_s) {
      e.peak_spike_mps2 = std::max(e.peak_spike_mps2, s.value);
      if (s.value > config_.spike_mps2) e.last_spike_s = s.stamp_s;
    }
  }
  double sum = 0.0;
  int n = 0;
  for (const Sample& s : thrust_) {
    if (s.stamp_s > now_s) break;
    newest_thrust = s.stamp_s;
    if (s.stamp_s >= now_s - config_.thrust_window_s) {
      sum += s.value;
      ++n;
    }
  }
  e.imu_ok = now_s - newest_imu <= config_.max_imu_age_s;
  e.thrust_ok = n > 0 && now_s - newest_thrust <= config_.max_thrust_age_s;
  if (n > 0) e.thrust_ratio = sum / n;
  e.spike = e.imu_ok && e.peak_spike_mps2 > config_.spike_mps2;
  e.thrust_low = e.thrust_ok && e.thrust_ratio < config_.contact_thrust_ratio;
  return e;
}

}  // namespace deckland
