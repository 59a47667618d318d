#pragma once
/// \file
/// \brief Atmospheric turbulence of the Dryden model in its low-altitude form (MIL-F-8785C, "Flying
/// Qualities of Piloted Airplanes", 1980, atmospheric disturbances; MIL-HDBK-1797, "Flying
/// Qualities of Piloted Aircraft", 1997): the gust velocity the air adds to its mean wind,
/// independent of the body that flies through it.
///
/// At altitude h above the sea (feet in the standard; clamped to [10, 1000] ft, the range of the
/// low-altitude model) with W20 the wind speed at 20 ft:
///
///     sigma_w = 0.1 W20,   sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
///     L_w = h,             L_u = L_v = h / (0.177 + 0.000823 h)^1.2            (feet)
///
/// and the spectra over the spatial frequency Omega (rad per unit length):
///
///     Phi_u(Omega) = sigma_u^2 (2 L_u / pi) / (1 + (L_u Omega)^2)
///     Phi_v(Omega) = sigma_v^2 (L_v / pi) (1 + 3 (L_v Omega)^2) / (1 + (L_v Omega)^2)^2
///     Phi_w(Omega)   likewise with L_w and sigma_w.
///
/// The turbulence is frozen in the air and carried past the vehicle at the speed V (Taylor's
/// hypothesis, as the standard assumes), so that a lag tau in time is a distance V tau: the
/// autocorrelations are
///
///     R_u(tau) = sigma_u^2 exp(-V tau / L_u)
///     R_v(tau) = sigma_v^2 (1 - V tau / (2 L_v)) exp(-V tau / L_v), R_w likewise.
///
/// V: an aircraft's airspeed in the standard. A multirotor hovers in the wind, which carries the
/// turbulence past it, so here V = max(|mean wind - vehicle velocity|, a floor): the speed of the
/// vehicle through the mean air, never zero (a frozen field at V = 0 would never change).
///
/// Realisation: each component is its shaping filter driven by white noise, H_u(s) of first
/// order and H_v, H_w = (1 + sqrt(3) T s) / (1 + T s)^2 (T = L / V), in states normalised to unit
/// output variance, discretised exactly over each step (the matrix exponential and the noise
/// covariance of the step in closed form), so that the samples have exactly the autocorrelations
/// above at any step while V and h hold, and the standard's sigma whatever their changes: the
/// filters' time constants follow V and L, and their outputs are scaled by the sigma of the
/// altitude. The components u (along the mean wind), v (across it, to its left) and w (up) are
/// rotated into the map frame by the mean wind's direction (map x when there is no mean wind).
///
/// SI inside (m, m/s); the standard's feet appear only in the altitude law (lowAltitude()).

#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace deckland::sim {

/// The run's random stream of the turbulence: streamSeed(seed, kTurbulenceStream) (sensors.h; the
/// models of run.cpp take the streams 1 to 7).
constexpr std::uint64_t kTurbulenceStream = 8;

/// The intensities and scale lengths of the low-altitude model at one altitude.
struct DrydenIntensity {
  double height_ft = 0;  ///< the altitude used, clamped to [10, 1000] ft
  double sigma_u_mps = 0, sigma_v_mps = 0, sigma_w_mps = 0;
  double length_u_m = 0, length_v_m = 0, length_w_m = 0;
};

class DrydenTurbulence {
 public:
  static constexpr double kFootM = 0.3048;
  static constexpr double kMinHeightFt = 10.0, kMaxHeightFt = 1000.0;

  /// The low-altitude law at `height_m` above the sea for a wind of `wind_20ft_mps` at 20 ft.
  static DrydenIntensity lowAltitude(double height_m, double wind_20ft_mps);

  /// \param wind_20ft_mps W20, m/s, >= 0
  /// \param mean_wind_w the mean wind (map x, y), m/s: the direction of u, and the air the
  ///        vehicle's speed is taken against
  /// \param min_speed_mps the floor of the speed V, m/s, > 0
  /// \param seed its own random stream; the filters start in their stationary distribution
  DrydenTurbulence(double wind_20ft_mps, const Eigen::Vector2d& mean_wind_w, double min_speed_mps,
                   std::uint64_t seed);

  /// Advance by `dt_s` at `height_m` above the sea for a vehicle at `vehicle_velocity_w`; returns
  /// the turbulence velocity in the map frame, m/s.
  Eigen::Vector3d step(double dt_s, double height_m, const Eigen::Vector3d& vehicle_velocity_w);
  /// The same at a given advection speed V (m/s, floored at the minimum).
  Eigen::Vector3d stepAtSpeed(double dt_s, double height_m, double speed_mps);

  /// The speed V the turbulence is carried past a vehicle at this velocity, m/s.
  double advectionSpeed(const Eigen::Vector3d& vehicle_velocity_w) const;
  /// The last velocity in the wind's axes: along (u), across to the left (v), up (w), m/s.
  const Eigen::Vector3d& uvw_mps() const { return uvw_; }
  /// The last velocity in the map frame, m/s.
  Eigen::Vector3d velocity_w() const;

 private:
  /// One exact step of a normalised second-order filter (v or w) over a = dt / T = V dt / L.
  void stepSecondOrder(Eigen::Vector2d& x, double a);

  double w20_mps_;
  Eigen::Vector2d mean_wind_w_;
  Eigen::Vector2d along_w_;  ///< unit vector of u in the map frame
  double min_speed_mps_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  double xu_ = 0;                                 ///< u's filter, unit variance
  Eigen::Vector2d xv_ = Eigen::Vector2d::Zero();  ///< v's filter, normalised states
  Eigen::Vector2d xw_ = Eigen::Vector2d::Zero();  ///< w's filter, normalised states
  Eigen::Vector3d uvw_ = Eigen::Vector3d::Zero();
};

}  // namespace deckland::sim
