#include "deckland_sim/sea.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace deckland::sim {

namespace {
constexpr double kG = 9.81;
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double piersonMoskowitz(double omega, double wind) {
  const double alpha = 8.1e-3, beta = 0.74;
  const double w0 = kG / wind;
  return alpha * kG * kG / std::pow(omega, 5) * std::exp(-beta * std::pow(w0 / omega, 4));
}

SeaMotion::SeaMotion(const SeaConfig& sea, const VesselConfig& vessel, double duration_s,
                     std::uint64_t seed)
    : vessel_(vessel) {
  std::mt19937_64 rng(seed ^ 0x5EA5EA5EA5EAULL);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int n = sea.components;
  const double lo = sea.band_radps[0], hi = sea.band_radps[1];
  const double dw = (hi - lo) / n;
  for (int i = 0; i < n; ++i) {
    const double w = lo + (i + u01(rng)) * dw;  // jittered inside its bin: no exact period
    omega_.push_back(w);
    amp_.push_back(std::sqrt(2.0 * piersonMoskowitz(w, sea.wind_speed_mps) * dw));
    Component c;
    c.omega_radps = w;
    c.amp_m = amp_.back();
    for (int k = 0; k < 3; ++k) {  // heave, roll, pitch: in this order from the random stream
      const double phase = 2 * kPi * u01(rng);
      phase_[k].push_back(phase);
      c.cos_phase[k] = std::cos(phase);
      c.sin_phase[k] = std::sin(phase);
    }
    components_.push_back(c);
  }
  // Scale on a 20 ms grid over the run.
  double hmin = 1e300, hmax = -1e300, rmax = 0, pmax = 0;
  const double T = std::max(duration_s, 1.0);
  for (double t = 0; t <= T; t += 0.02) {
    double v[3];
    sums(t, v, nullptr);
    hmin = std::min(hmin, v[0]);
    hmax = std::max(hmax, v[0]);
    rmax = std::max(rmax, std::abs(v[1]));
    pmax = std::max(pmax, std::abs(v[2]));
  }
  heave_scale_ = hmax > hmin ? sea.heave_peak_to_peak_m / (hmax - hmin) : 0.0;
  roll_scale_ = rmax > 0 ? sea.roll_amplitude_deg * kPi / 180 / rmax : 0.0;
  pitch_scale_ = pmax > 0 ? sea.pitch_amplitude_deg * kPi / 180 / pmax : 0.0;
}

void SeaMotion::sums(double t, double value[3], double rate[3]) const {
  // cos(w t + phi) = cos(w t) cos(phi) - sin(w t) sin(phi), and
  // sin(w t + phi) = sin(w t) cos(phi) + cos(w t) sin(phi): one sine and cosine per component for
  // the three sums, which share the frequencies.
  double v[3] = {0, 0, 0}, dv[3] = {0, 0, 0};
  for (const Component& c : components_) {
    const double arg = c.omega_radps * t;
    const double cw = std::cos(arg), sw = std::sin(arg);
    for (int k = 0; k < 3; ++k) {
      v[k] += c.amp_m * (cw * c.cos_phase[k] - sw * c.sin_phase[k]);
      if (rate) dv[k] -= c.amp_m * c.omega_radps * (sw * c.cos_phase[k] + cw * c.sin_phase[k]);
    }
  }
  for (int k = 0; k < 3; ++k) {
    value[k] = v[k];
    if (rate) rate[k] = dv[k];
  }
}

DeckState SeaMotion::at(double t) const {
  DeckState s;
  double v[3], dv[3];
  sums(t, v, dv);
  s.heave_m = heave_scale_ * v[0];
  s.roll_rad = roll_scale_ * v[1];
  s.pitch_rad = pitch_scale_ * v[2];
  const double dh = heave_scale_ * dv[0], droll = roll_scale_ * dv[1],
               dpitch = pitch_scale_ * dv[2];
  // Heading psi(t) = psi0 + r t (vessel.turn_rate_dps); the pad moves along the arc of radius
  // v / r (a straight line for r = 0), its velocity along the heading.
  const double psi0 = vessel_.heading_deg * kPi / 180;
  const double r = vessel_.turn_rate_dps * kPi / 180;
  const double psi = psi0 + r * t;
  const Eigen::Vector2d dir(std::cos(psi), std::sin(psi));
  Eigen::Vector2d xy;
  if (std::abs(r) * std::max(t, 1.0) < 1e-9) {
    xy = vessel_.pad_start + vessel_.speed_mps * t * dir;
  } else {
    xy = vessel_.pad_start +
         vessel_.speed_mps / r *
             Eigen::Vector2d(std::sin(psi) - std::sin(psi0), std::cos(psi0) - std::cos(psi));
  }
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Rx =
      Eigen::AngleAxisd(s.roll_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d Ry =
      Eigen::AngleAxisd(s.pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  s.wMd.linear() = Rz * Rx * Ry;
  s.wMd.translation() = Eigen::Vector3d(xy.x(), xy.y(), vessel_.deck_height_m + s.heave_m);
  s.velocity_w = Eigen::Vector3d(vessel_.speed_mps * dir.x(), vessel_.speed_mps * dir.y(), dh);
  // R = Rz(psi) Rx(phi) Ry(theta): w = psi' ez + Rz (phi' ex + Rx(phi) theta' ey).
  s.angular_velocity_w =
      r * Eigen::Vector3d::UnitZ() +
      Rz * (droll * Eigen::Vector3d::UnitX() + Rx * (dpitch * Eigen::Vector3d::UnitY()));
  return s;
}

}  // namespace deckland::sim
