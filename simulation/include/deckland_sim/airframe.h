#pragma once
/// \file
/// \brief The real airframe against the autopilot's idea of it: per-run mass, thrust and drag
/// within a build's uncertainty, a battery whose thrust sags over the flight, and ground effect
/// near the deck. The autopilot flies on the nominal QuadConfig; World moves the body with these.

#include <cstdint>

#include "deckland_sim/scenario.h"

namespace deckland::sim {

/// The airframe of one run.
struct Airframe {
  double mass_kg = 1.5;      ///< the body's true mass, kg
  double thrust_scale = 1;   ///< true thrust per commanded thrust (propellers, motors, ESCs)
  double drag_coeff = 0.25;  ///< true linear drag, N per m/s of air speed
};

/// The run's airframe: the nominal one with each of mass, thrust and drag scaled by
/// 1 + std_frac * N(0, 1) (clamped to [0.5, 1.5]), drawn from `seed`'s own stream; the nominal
/// one when every std_frac is 0.
Airframe drawAirframe(const QuadConfig& nominal, std::uint64_t seed);

/// The thrust of a battery drained for t_s against its full thrust: 1 - sag_frac * t_s /
/// battery_full_s (a linear sag of the pack voltage), at least 1 - sag_frac; 1 with sag_frac 0.
double batteryThrustFactor(const QuadConfig& quad, double t_s);

/// Ground effect (Cheeseman and Bennett): the thrust in ground effect over the thrust out of it,
/// 1 / (1 - (R / 4 z)^2) at a height z of the rotors above the surface under them, R the rotor
/// radius; 1 far from it, at most kMaxGroundEffect close to it.
double groundEffectFactor(double rotor_height_m, double rotor_radius_m);
constexpr double kMaxGroundEffect = 1.3;

}  // namespace deckland::sim
