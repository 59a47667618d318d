#pragma once
/// \file
/// \brief Wave-driven motion of the deck: heave, roll and pitch from a band-limited
/// Pierson-Moskowitz sea, and the vessel's forward motion.
///
/// Heave h(t) = s * sum_i a_i cos(w_i t + phi_i), a_i = sqrt(2 S(w_i) dw) with the
/// Pierson-Moskowitz spectrum S(w) = alpha g^2 / w^5 exp(-beta (w0 / w)^4), alpha = 8.1e-3, beta =
/// 0.74, w0 = g / U (U the wind speed), w_i in the kept band with a random jitter inside each bin
/// and phi_i uniform, both from the seed. The scale s makes max h - min h over [0, duration] equal
/// to the scenario's peak to peak (on a 20 ms grid). Roll and pitch are sums over the same
/// components with their own random phases, scaled so that their largest magnitude is the
/// scenario's amplitude.
///
/// Frames: `d` (deck) is the pad frame of docs/architecture.md (origin at the pad centre on its
/// surface, x towards the bow, z up). wMd = [Rz(heading) Rx(roll) Ry(pitch) | p(t)], p(t) =
/// (pad_start + speed t (cos heading, sin heading), deck_height + h(t)).

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

#include "deckland_sim/scenario.h"

namespace deckland::sim {

/// Pose and velocity of the deck at one time, in the world.
struct DeckState {
  Eigen::Isometry3d wMd = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity_w = Eigen::Vector3d::Zero();          ///< of the pad centre, m/s
  Eigen::Vector3d angular_velocity_w = Eigen::Vector3d::Zero();  ///< rad/s, world frame
  double heave_m = 0, roll_rad = 0, pitch_rad = 0;
};

/// Pierson-Moskowitz spectral density S(w), m^2 s / rad, for a wind speed (m/s) and w (rad/s).
double piersonMoskowitz(double omega_radps, double wind_speed_mps);

class SeaMotion {
 public:
  /// \param duration_s the run length over which the peak to peak and amplitudes hold
  SeaMotion(const SeaConfig& sea, const VesselConfig& vessel, double duration_s,
            std::uint64_t seed);

  DeckState at(double t_s) const;

  /// The components (rad/s and unscaled amplitude, m), for tests and docs.
  const std::vector<double>& frequencies() const { return omega_; }
  const std::vector<double>& amplitudes() const { return amp_; }
  /// The components' phases (rad) in heave (k = 0), roll (1) and pitch (2), for tests and docs.
  const std::vector<double>& phases(int k) const { return phase_[k]; }
  double heaveScale() const { return heave_scale_; }
  double rollScale() const { return roll_scale_; }
  double pitchScale() const { return pitch_scale_; }

 private:
  /// One wave component: its frequency, unscaled amplitude, and the cosine and sine of its phase
  /// in heave, roll and pitch (in this order).
  struct Component {
    double omega_radps = 0, amp_m = 0;
    double cos_phase[3] = {1, 1, 1}, sin_phase[3] = {0, 0, 0};
  };
  /// The unscaled sums of heave, roll and pitch at t, sum_i a_i cos(w_i t + phi_k,i), and their
  /// rates if `rate` is not null.
  void sums(double t, double value[3], double rate[3]) const;

  VesselConfig vessel_;
  std::vector<double> omega_, amp_;
  std::vector<double> phase_[3];  // heave, roll, pitch
  std::vector<Component> components_;
  double heave_scale_ = 0, roll_scale_ = 0, pitch_scale_ = 0;
};

}  // namespace deckland::sim
