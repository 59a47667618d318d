// The height-consistency check (height_check.h): the range against the camera and the odometry.
#include "deckland/guidance/height_check.h"

#include <algorithm>
#include <cmath>

#include "guidance/format.h"

namespace deckland {

using detail::fmt;

HeightConsistencyCheck::HeightConsistencyCheck(const HeightCheckParams& params) : params_(params) {
  params_.validate();
}

void HeightConsistencyCheck::reset() {
  verdict_ = HeightCheckVerdict{};
  counters_ = HeightCheckCounters{};
  veto_started_ = false;
  camera_h_m_ = camera_stamp_s_ = std::numeric_limits<double>::quiet_NaN();
  camera_vehicle_z_m_ = 0.0;
  pad_z_m_ = pad_stamp_s_ = std::numeric_limits<double>::quiet_NaN();
  heave_.clear();
  last_judged_s_ = -std::numeric_limits<double>::infinity();
  last_agreed_ = false;
  disagreeing_ = false;
}

void HeightConsistencyCheck::observeCamera(double now_s, const VehicleState& vehicle,
                                           const std::optional<PadEstimate>& camera,
                                           const Eigen::Isometry3d& bMc) {
  if (!camera || !camera->found || !camera->reliable || !std::isfinite(camera->stamp_s) ||
      camera->stamp_s == camera_stamp_s_ || !camera->cMp.matrix().allFinite() ||
      !bMc.matrix().allFinite() || !vehicle.q_wb.coeffs().allFinite() ||
      vehicle.q_wb.norm() < 0.5 || !vehicle.position_w.allFinite() ||
      !vehicle.velocity_w.allFinite()) {
    return;
  }
  // The camera's distance to the pad along the vertical: the pad centre in the body frame
  // (bMc cMp), turned into the world by the attitude; the body origin is -z of it above the pad.
  const Eigen::Vector3d p_b = bMc * camera->cMp.translation();
  const double h = -(vehicle.q_wb.normalized() * p_b).z();
  if (!std::isfinite(h)) return;
  camera_h_m_ = h;
  camera_stamp_s_ = camera->stamp_s;
  // The vehicle's height at the capture, from its height and vertical speed now.
  camera_vehicle_z_m_ =
      vehicle.position_w.z() - vehicle.velocity_w.z() * std::max(0.0, now_s - camera->stamp_s);
}

void HeightConsistencyCheck::observePad(const PadObservation& pad) {
  if (!pad.valid || !std::isfinite(pad.stamp_s) || !pad.position_w.allFinite() ||
      pad.stamp_s == pad_stamp_s_) {
    return;
  }
  pad_z_m_ = pad.position_w.z();
  pad_stamp_s_ = pad.stamp_s;
  if (params_.heave_window_s > 0.0) {
    heave_.emplace_back(pad.stamp_s, pad.position_w.z());
    while (!heave_.empty() && heave_.front().first < pad.stamp_s - params_.heave_window_s) {
      heave_.pop_front();
    }
  }
}

double HeightConsistencyCheck::deckMotion(double age_s) const {
  double d = params_.max_deck_speed_mps * std::max(0.0, age_s);
  // The heave seen bounds it, once the pad heights cover half the window at least.
  if (params_.heave_window_s > 0.0 && heave_.size() >= 2 &&
      heave_.back().first - heave_.front().first >= 0.5 * params_.heave_window_s) {
    double lo = heave_.front().second, hi = lo;
    for (const auto& s : heave_) {
      lo = std::min(lo, s.second);
      hi = std::max(hi, s.second);
    }
    d = std::min(d, hi - lo);
  }
  return d;
}

const HeightCheckVerdict& HeightConsistencyCheck::update(double now_s, const VehicleState& vehicle,
                                                         const PadObservation& pad,
                                                         const std::optional<PadEstimate>& camera,
                                                         const Eigen::Isometry3d& bMc,
                                                         bool range_usable, double range_height_m) {
  observeCamera(now_s, vehicle, camera, bMc);
  observePad(pad);
  HeightCheckVerdict v;
  veto_started_ = false;
  v.judged = params_.enabled && range_usable && std::isfinite(range_height_m) &&
             std::isfinite(now_s) && std::isfinite(vehicle.position_w.z());
  if (!v.judged) {
    verdict_ = v;
    return verdict_;
  }
  ++counters_.judged;
  v.range_m = range_height_m;
  const double z = vehicle.position_w.z();
  const HeightCheckParams& p = params_;
  std::string refs;  // each reference's figure, for the reason
  bool any = false, agree = true;
  auto judge = [&](const char* name, double expected, double allow, double* out_m,
                   double* out_allow) {
    *out_m = expected;
    *out_allow = allow;
    any = true;
    const bool ok = std::abs(range_height_m - expected) <= allow;
    agree = agree && ok;
    if (!refs.empty()) refs += ", ";
    refs += std::string(name) + " " + fmt(expected) + " +- " + fmt(allow) + " m";
  };
  const double camera_age = now_s - camera_stamp_s_;
  if (std::isfinite(camera_h_m_) && camera_age >= -1e-3 && camera_age <= p.camera_max_age_s) {
    ++counters_.camera;
    judge("the camera", camera_h_m_ + (z - camera_vehicle_z_m_) + p.range_offset_m,
          p.tolerance_m + deckMotion(camera_age), &v.camera_m, &v.camera_allow_m);
  }
  const double pad_age = now_s - pad_stamp_s_;
  if (std::isfinite(pad_z_m_) && pad_age >= -1e-3 && pad_age <= p.pad_max_age_s) {
    ++counters_.odometry;
    judge("the odometry", z - pad_z_m_ + p.range_offset_m, p.tolerance_m + deckMotion(pad_age),
          &v.odometry_m, &v.odometry_allow_m);
  }
  if (any) {
    last_judged_s_ = now_s;
    last_agreed_ = agree;
    v.consistent = agree;
    if (!agree) v.why = "the range says " + fmt(range_height_m) + " m, " + refs;
  } else if (now_s - last_judged_s_ <= p.agreement_hold_s) {
    ++counters_.held;
    v.held = true;
    v.consistent = last_agreed_;
    if (!last_agreed_) v.why = "the range says " + fmt(range_height_m) + " m, disagreeing before";
  } else {
    v.consistent = false;
    v.why = "the range says " + fmt(range_height_m) + " m, no camera or pad reference";
  }
  if (!v.consistent) {
    ++counters_.disagreeing;
    if (!disagreeing_) {
      ++counters_.vetoes;
      veto_started_ = true;
    }
  }
  disagreeing_ = !v.consistent;
  verdict_ = v;
  return verdict_;
}

}  // namespace deckland
