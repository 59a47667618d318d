#include "deckland_sim/airframe.h"

#include <algorithm>
#include <random>

namespace deckland::sim {

Airframe drawAirframe(const QuadConfig& nominal, std::uint64_t seed) {
  Airframe a;
  a.mass_kg = nominal.mass_kg;
  a.drag_coeff = nominal.drag_coeff;
  const bool varies =
      nominal.mass_std_frac > 0 || nominal.thrust_std_frac > 0 || nominal.drag_std_frac > 0;
  if (!varies) return a;
  std::mt19937_64 rng(seed ^ 0x5EED41F7A3E0ULL);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto factor = [&](double std_frac) { return std::clamp(1.0 + std_frac * n01(rng), 0.5, 1.5); };
  a.mass_kg *= factor(nominal.mass_std_frac);
  a.thrust_scale = factor(nominal.thrust_std_frac);
  a.drag_coeff *= factor(nominal.drag_std_frac);
  return a;
}

double batteryThrustFactor(const QuadConfig& quad, double t_s) {
  if (quad.battery_sag_frac <= 0) return 1.0;
  const double drained = std::clamp(t_s / quad.battery_full_s, 0.0, 1.0);
  return 1.0 - quad.battery_sag_frac * drained;
}

double groundEffectFactor(double rotor_height_m, double rotor_radius_m) {
  if (!(rotor_radius_m > 0)) return 1.0;
  if (!(rotor_height_m > 0)) return kMaxGroundEffect;
  const double r = rotor_radius_m / (4.0 * rotor_height_m);
  const double out_over_in = 1.0 - r * r;
  return out_over_in <= 1.0 / kMaxGroundEffect ? kMaxGroundEffect : 1.0 / out_over_in;
}

}  // namespace deckland::sim
