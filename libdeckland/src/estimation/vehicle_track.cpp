#include "deckland/estimation/vehicle_track.h"

#include <cmath>

namespace deckland {

std::string toString(StateReject reject) {
  switch (reject) {
    case StateReject::kNone:
      return "none";
    case StateReject::kNotFinite:
      return "not finite";
    case StateReject::kOutOfOrder:
      return "older than the newest state";
  }
  return "unknown";
}

VehicleTrack::VehicleTrack(const StateSmootherConfig& smoothing, double span_s)
    : smoother_(smoothing), history_(span_s), stamp_delay_s_(smoothing.stamp_delay_s) {}

StateReject VehicleTrack::add(const VehicleState& stamped) {
  VehicleState estimate = stamped;
  estimate.stamp_s -= stamp_delay_s_;  // the time it describes (StateSmootherConfig)
  // Refused before it reaches the smoother: a stamp going backwards (or NaN) would restart it.
  if (!std::isfinite(estimate.stamp_s)) return StateReject::kNotFinite;
  if (!history_.empty() && estimate.stamp_s < history_.newest().stamp_s) {
    return StateReject::kOutOfOrder;
  }
  return history_.add(smoother_.smooth(estimate)) ? StateReject::kNone : StateReject::kNotFinite;
}

bool VehicleTrack::covers(double t) const {
  return !history_.empty() && std::isfinite(t) && t >= history_.oldest().stamp_s &&
         t <= history_.newest().stamp_s + 0.1;
}

}  // namespace deckland
