#include "deckland_sim/turbulence.h"

#include <algorithm>
#include <cmath>

namespace deckland::sim {

namespace {

// The output of the normalised second-order filter (v, w): y = C x with C = [sqrt(3), 1 - sqrt(3)].
// States: x1 the first lag of the white noise, x2 the second lag of x1 (both of time constant T);
// the numerator 1 + sqrt(3) T s makes y = x2 + sqrt(3) T x2' = sqrt(3) x1 + (1 - sqrt(3)) x2.
// In units where the noise drives them to the stationary covariance P = [[1/2, 1/4], [1/4, 1/4]],
// C P C^T = 1: unit output variance, and C exp(A tau) P C^T = (1 - tau / 2T) exp(-tau / T).
const double kSqrt3 = std::sqrt(3.0);
double outputOf(const Eigen::Vector2d& x) { return kSqrt3 * x.x() + (1 - kSqrt3) * x.y(); }

// I_n(x) = integral over [0, x] of s^n exp(-2 s) ds, n = 0, 1, 2: the noise covariance of one step
// of x = dt / T, Q = [[I_0, I_1], [I_1, I_2]] (normalised as P above). A series for small x, where
// the closed forms lose their digits to cancellation.
double integralPowExp(int n, double x) {
  if (x < 0.5) {
    // sum over k of (-2)^k x^(n+k+1) / (k! (n+k+1))
    double term = std::pow(x, n + 1), sum = 0;  // term = (-2x)^k x^(n+1) / k!
    for (int k = 0; k < 60; ++k) {
      const double add = term / (n + k + 1);
      sum += add;
      if (std::abs(add) < 1e-17 * std::abs(sum)) break;
      term *= -2 * x / (k + 1);
    }
    return sum;
  }
  const double e = std::exp(-2 * x);
  switch (n) {
    case 0:
      return 0.5 * (1 - e);
    case 1:
      return 0.25 * (1 - e * (1 + 2 * x));
    default:
      return 0.25 * (1 - e * (1 + 2 * x + 2 * x * x));
  }
}

}  // namespace

DrydenIntensity DrydenTurbulence::lowAltitude(double height_m, double wind_20ft_mps) {
  DrydenIntensity d;
  d.height_ft = std::clamp(height_m / kFootM, kMinHeightFt, kMaxHeightFt);
  const double h_ft = d.height_ft;
  const double k = 0.177 + 0.000823 * h_ft;
  d.sigma_w_mps = 0.1 * wind_20ft_mps;
  d.sigma_u_mps = d.sigma_v_mps = d.sigma_w_mps / std::pow(k, 0.4);
  const double length_w_ft = h_ft, length_uv_ft = h_ft / std::pow(k, 1.2);
  d.length_w_m = length_w_ft * kFootM;
  d.length_u_m = d.length_v_m = length_uv_ft * kFootM;
  return d;
}

DrydenTurbulence::DrydenTurbulence(double wind_20ft_mps, const Eigen::Vector2d& mean_wind_w,
                                   double min_speed_mps, std::uint64_t seed)
    : w20_mps_(wind_20ft_mps),
      mean_wind_w_(mean_wind_w),
      along_w_(mean_wind_w.norm() > 0 ? Eigen::Vector2d(mean_wind_w.normalized())
                                      : Eigen::Vector2d::UnitX()),
      min_speed_mps_(min_speed_mps),
      rng_(seed) {
  // The stationary distribution: u of unit variance, v and w of covariance P (Cholesky factor
  // [[1/sqrt(2), 0], [sqrt(2)/4, 1/sqrt(8)]]).
  xu_ = n01_(rng_);
  for (Eigen::Vector2d* x : {&xv_, &xw_}) {
    const double a = n01_(rng_), b = n01_(rng_);
    *x = Eigen::Vector2d(a / std::sqrt(2.0), std::sqrt(2.0) / 4 * a + b / std::sqrt(8.0));
  }
}

double DrydenTurbulence::advectionSpeed(const Eigen::Vector3d& vehicle_velocity_w) const {
  const Eigen::Vector3d air_w(mean_wind_w_.x(), mean_wind_w_.y(), 0);
  return std::max((air_w - vehicle_velocity_w).norm(), min_speed_mps_);
}

Eigen::Vector3d DrydenTurbulence::step(double dt_s, double height_m,
                                       const Eigen::Vector3d& vehicle_velocity_w) {
  return stepAtSpeed(dt_s, height_m, advectionSpeed(vehicle_velocity_w));
}

void DrydenTurbulence::stepSecondOrder(Eigen::Vector2d& x, double a) {
  if (!(a > 0)) return;  // no time: no change
  // exp(A dt) with A = (1/T) [[-1, 0], [1, -1]]: exp(-a) [[1, 0], [a, 1]], a = dt / T.
  const double e = std::exp(-a);
  const Eigen::Vector2d mean(e * x.x(), e * (a * x.x() + x.y()));
  // The step's noise, of covariance Q = [[I0, I1], [I1, I2]] (a), by its Cholesky factor.
  const double q11 = integralPowExp(0, a), q12 = integralPowExp(1, a), q22 = integralPowExp(2, a);
  const double l11 = std::sqrt(q11), l21 = q12 / l11;
  const double l22 = std::sqrt(std::max(q22 - l21 * l21, 0.0));
  const double n1 = n01_(rng_), n2 = n01_(rng_);
  x = mean + Eigen::Vector2d(l11 * n1, l21 * n1 + l22 * n2);
}

Eigen::Vector3d DrydenTurbulence::stepAtSpeed(double dt_s, double height_m, double speed_mps) {
  const double v_mps = std::max(speed_mps, min_speed_mps_);
  const DrydenIntensity d = lowAltitude(height_m, w20_mps_);
  // u: first order, exact: x <- exp(-dt/T) x + sqrt(1 - exp(-2 dt/T)) n, T = L_u / V.
  const double au = v_mps * dt_s / d.length_u_m;
  xu_ = std::exp(-au) * xu_ + std::sqrt(-std::expm1(-2 * au)) * n01_(rng_);
  stepSecondOrder(xv_, v_mps * dt_s / d.length_v_m);
  stepSecondOrder(xw_, v_mps * dt_s / d.length_w_m);
  uvw_ = Eigen::Vector3d(d.sigma_u_mps * xu_, d.sigma_v_mps * outputOf(xv_),
                         d.sigma_w_mps * outputOf(xw_));
  return velocity_w();
}

Eigen::Vector3d DrydenTurbulence::velocity_w() const {
  const Eigen::Vector2d left_w(-along_w_.y(), along_w_.x());
  const Eigen::Vector2d xy = uvw_.x() * along_w_ + uvw_.y() * left_w;
  return {xy.x(), xy.y(), uvw_.z()};
}

}  // namespace deckland::sim
