#pragma once
// The closed-loop world of ClosedLoopTest and bench/guidance_eval: an idealised point-mass vehicle
// (first-order tracking of the position setpoint, tau 0.5 s) over a deck heaving with two sines
// (0.3 and 0.2 of the peak to peak at omega and 1.6 omega), rolling and pitching; a 30 Hz camera
// with 30 ms latency and 1 cm noise inside a cone of view up to 4.6 m; a 30 Hz rangefinder with
// 1 cm noise, 2 % spikes and 2 % no-echo zeros through the RangeFilter; a noisy vessel GPS at
// 2 Hz for a vessel under way; control at 50 Hz. No rendering, no physics engine: it checks the
// logic end to end, it does not replace the simulator.

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <utility>
#include <random>
#include <string>
#include <vector>

#include "LandingRecord.h"
#include "deckland/guidance/mission.h"
#include "deckland/guidance/params.h"
#include "deckland/estimation/range_filter.h"

namespace deckland_test {

using Eigen::Vector2d;
using Eigen::Vector3d;

/// With DECKLAND_CLOSED_LOOP_LOG set, a test's per-seed figures printed (printf's format).
#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
inline void
closedLoopLog(const char* format, ...) {
  if (!std::getenv("DECKLAND_CLOSED_LOOP_LOG")) return;
  va_list args;
  va_start(args, format);
  std::vprintf(format, args);
  va_end(args);
}

/// The sea state of the idealised deck.
struct Sea {
  double omega_radps = 0.8;  // main heave frequency
  double heave_pp_m = 0.5;   // peak to peak (two components summing to it)
  double tilt_amp_rad = 3.0 * M_PI / 180;
  double vessel_speed_mps = 0.0;  // along +x
  double vehicle_tau_s = 0.5;     // the vehicle's first-order position time constant
  /// A rangefinder dropout (no echo at all) of range_dropout_s, starting this long after the
  /// first entry into compensation; negative: none.
  double range_dropout_after_compensation_s = -1.0;
  double range_dropout_s = 1.0;
  /// Each range reading reaches the filter this long after its capture (stamped at its capture,
  /// not compensated), s.
  double range_latency_s = 0.0;
  /// 1-sigma noise of each frame's deck roll and pitch, rad (the simulator's vision: about 0.02).
  double tilt_noise_rad = 0.005;
  /// > 0: roll and pitch are each a sum of this many sines spread over [0.5, 1.5] x omega_radps
  /// with random phases (a broad band, as the simulator's sea), of the same RMS as the single sine.
  int tilt_components = 0;
  /// A camera outage (no pad observation at all) of camera_outage_s, starting this long after the
  /// first entry into landing; negative: none.
  double camera_outage_after_landing_s = -1.0;
  double camera_outage_s = 2.0;
};

struct Deck {
  Sea sea;
  double phase = 0.0;
  double deck_height_m = 0.5;
  // Heave: 0.3 and 0.2 of the peak to peak at omega and 1.6 omega (|sum| <= pp / 2).
  double z(double t) const {
    const double a = sea.heave_pp_m;
    return deck_height_m + 0.3 * a * std::sin(sea.omega_radps * t + phase) +
           0.2 * a * std::sin(1.6 * sea.omega_radps * t + 2 * phase);
  }
  double vz(double t) const {
    const double a = sea.heave_pp_m, w = sea.omega_radps;
    return 0.3 * a * w * std::cos(w * t + phase) +
           0.2 * a * 1.6 * w * std::cos(1.6 * w * t + 2 * phase);
  }
  std::vector<double> tilt_omega, roll_phase, pitch_phase;  // sea.tilt_components > 0
  double band(const std::vector<double>& phase, double t) const {
    double y = 0.0;
    for (std::size_t i = 0; i < tilt_omega.size(); ++i) y += std::sin(tilt_omega[i] * t + phase[i]);
    return sea.tilt_amp_rad * y / std::sqrt(static_cast<double>(tilt_omega.size()));
  }
  double roll(double t) const {
    if (!tilt_omega.empty()) return band(roll_phase, t);
    return sea.tilt_amp_rad * std::sin(0.9 * sea.omega_radps * t + 1);
  }
  double pitch(double t) const {
    if (!tilt_omega.empty()) return band(pitch_phase, t);
    return sea.tilt_amp_rad * std::sin(1.1 * sea.omega_radps * t);
  }
  Vector2d xy(double t) const { return Vector2d(sea.vessel_speed_mps * t, 0.0); }
};

struct Outcome {
  bool landed = false;
  double time_s = 0;
  double touchdown_error_m = 1e9;
  double touchdown_rel_vz_mps = 1e9;
  double touchdown_height_m = 1e9;
  double touchdown_tilt_rad = 1e9;
  double min_height_before_cut_m = 1e9;
  double min_height_in_range_dropout_m = 1e9;  ///< during Sea's range dropout, m
  /// Calm window: the fastest descent relative to the deck commanded in a planned final
  /// approach (the vertical velocity fed forward minus the deck's true one), m/s; 0 if none.
  double max_approach_command_mps = 0;
  double camera_outage_from_s = -1;  ///< Sea's camera outage began at, s (-1: none)
  int aborts = 0;
  std::array<double, deckland::kLandingStateCount> time_in{};
  std::array<bool, deckland::kLandingStateCount> visited{};
  bool gave_up = false;
  /// Transitions and events merged (an event from its state to itself), as outcome.json lists them.
  std::vector<deckland::Transition> log;
};

/// Fly a mission file over the deck from `start` (world, m) with the pad starting at pad_start;
/// every random draw derives from `seed`. Returns the truth at the motor cut.
inline Outcome fly(const std::string& mission_path, const Vector3d& start, const Sea& sea,
                   const Vector2d& pad_start, unsigned seed, const deckland::LandingConfig& cfg,
                   double limit_s = 240) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Deck deck;
  deck.sea = sea;
  deck.phase = 2 * M_PI * u01(rng);
  for (int i = 0; i < sea.tilt_components; ++i) {
    const double f = 0.5 + (i + u01(rng)) / sea.tilt_components;  // jittered in its bin
    deck.tilt_omega.push_back(f * sea.omega_radps);
    deck.roll_phase.push_back(2 * M_PI * u01(rng));
    deck.pitch_phase.push_back(2 * M_PI * u01(rng));
  }
  auto pad_xy = [&](double t) -> Vector2d { return pad_start + deck.xy(t); };

  deckland::MissionSequencer seq(deckland::loadMission(mission_path), cfg);
  deckland::RangeFilter filter(cfg.range_filter);

  const double dt = 0.005, tau = sea.vehicle_tau_s;  // integration step, vehicle time constant
  const double control_period = 0.02, camera_period = 1.0 / 30, range_period = 1.0 / 30;
  const double camera_latency = 0.03;
  double next_control = 0, next_camera = 0, next_range = 0, next_gps = 0;
  deckland::GuidanceInput in;
  in.vehicle.position_w = start;
  Vector3d p = start, v = Vector3d::Zero(), sp = start;
  std::deque<deckland::PadObservation> in_flight;
  std::deque<deckland::PadEstimate> in_flight_cam;
  std::deque<std::pair<double, double>> range_in_flight;  // (capture stamp, range)
  // A downward camera: optical z = -body z, image x = -body y, image y = -body x.
  in.bMc.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  Outcome o;
  bool cut = false;
  double compensation_at = -1.0;  // first entry into compensation, s
  auto inDropout = [&](double t) {
    if (sea.range_dropout_after_compensation_s < 0 || compensation_at < 0) return false;
    const double t0 = compensation_at + sea.range_dropout_after_compensation_s;
    return t >= t0 && t < t0 + sea.range_dropout_s;
  };
  double landing_at = -1.0;  // first entry into landing, s
  auto inOutage = [&](double t) {
    if (sea.camera_outage_after_landing_s < 0 || landing_at < 0) return false;
    const double t0 = landing_at + sea.camera_outage_after_landing_s;
    if (t >= t0 && o.camera_outage_from_s < 0) o.camera_outage_from_s = t0;
    return t >= t0 && t < t0 + sea.camera_outage_s;
  };
  for (double t = 0; t < limit_s && !cut; t += dt) {
    // Vehicle: first-order tracking of the position setpoint, on the ground until it lifts.
    v = (sp - p) / tau;
    p += v * dt;
    const double h_true = p.z() - deck.z(t);
    const bool over_deck = (p.head<2>() - pad_xy(t)).norm() < 0.35;
    if (over_deck && t > 1) o.min_height_before_cut_m = std::min(o.min_height_before_cut_m, h_true);
    if (inDropout(t))
      o.min_height_in_range_dropout_m = std::min(o.min_height_in_range_dropout_m, h_true);

    // Camera: pad seen from up to ~4.5 m, within a cone of the field of view.
    if (t >= next_camera) {
      next_camera += camera_period;
      const Vector2d e = pad_xy(t) - p.head<2>();
      const bool visible =
          h_true > 0.05 && h_true < 4.6 && e.norm() < 0.7 * h_true + 0.3 && !inOutage(t);
      if (visible) {
        deckland::PadObservation obs;
        obs.stamp_s = t;
        obs.valid = true;
        obs.position_w = Vector3d(pad_xy(t).x() + 0.01 * n01(rng), pad_xy(t).y() + 0.01 * n01(rng),
                                  deck.z(t) + 0.01 * n01(rng));
        obs.deck_roll_rad = deck.roll(t) + sea.tilt_noise_rad * n01(rng);
        obs.deck_pitch_rad = deck.pitch(t) + sea.tilt_noise_rad * n01(rng);
        in_flight.push_back(obs);  // delivered camera_latency later
        // The camera-frame estimate it came from (for the PBVS law): cMp = (wMb bMc)^-1 wMp.
        Eigen::Isometry3d wMp = Eigen::Isometry3d::Identity();
        wMp.translation() = obs.position_w;
        wMp.linear() = (Eigen::AngleAxisd(obs.deck_pitch_rad, Vector3d::UnitY()) *
                        Eigen::AngleAxisd(obs.deck_roll_rad, Vector3d::UnitX()))
                           .toRotationMatrix();
        Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
        wMb.translation() = p;
        deckland::PadEstimate est;
        est.stamp_s = t;
        est.found = true;
        est.reliable = true;
        est.cMp = (wMb * in.bMc).inverse() * wMp;
        in_flight_cam.push_back(est);
      }
    }
    while (!in_flight.empty() && t >= in_flight.front().stamp_s + camera_latency) {
      in.pad = in_flight.front();
      in.pad_camera = in_flight_cam.front();
      in_flight.pop_front();
      in_flight_cam.pop_front();
    }
    // Rangefinder: noise, 2 % spikes, 2 % dropouts, its maximum when out of range.
    if (t >= next_range) {
      next_range += range_period;
      double r = h_true + 0.01 * n01(rng);
      if (r >= cfg.range_filter.max_range_m || r <= 0)
        r = r <= 0 ? 0.0 : cfg.range_filter.max_range_m;
      const double draw = u01(rng);
      if (draw < 0.02) r += 0.5 + u01(rng);
      if (draw > 0.98 || inDropout(t)) r = 0.0;  // no echo
      range_in_flight.emplace_back(t, r);
    }
    while (!range_in_flight.empty() && t >= range_in_flight.front().first + sea.range_latency_s) {
      filter.update(range_in_flight.front().first, range_in_flight.front().second);
      range_in_flight.pop_front();
    }
    // Vessel GPS for a vessel under way: 1 m noise at 2 Hz.
    if (sea.vessel_speed_mps > 0 && t >= next_gps) {
      next_gps += 0.5;
      seq.setApproximatePad(pad_xy(t) + Vector2d(n01(rng), n01(rng)));
    }
    // Control at 50 Hz.
    if (t >= next_control) {
      next_control += control_period;
      in.stamp_s = t;
      in.vehicle.stamp_s = t;
      in.vehicle.position_w = p;
      in.vehicle.velocity_w = v;
      in.range = filter.estimate(t);
      const deckland::MissionOutput out = seq.step(in);
      if (compensation_at < 0 && seq.landing().state() == deckland::LandingState::kCompensation) {
        compensation_at = t;
      }
      if (landing_at < 0 && seq.landing().state() == deckland::LandingState::kLanding)
        landing_at = t;
      sp = out.setpoint.position_w;
      const deckland::CalmWindowPlan& plan = seq.landing().calmWindowPlan();
      if (plan.active && plan.descending && !plan.fallback && out.setpoint.has_velocity_ff) {
        o.max_approach_command_mps =
            std::max(o.max_approach_command_mps, deck.vz(t) - out.setpoint.velocity_ff_w.z());
      }
      if (out.setpoint.motor_cut) {
        cut = true;
        o.landed = true;
        o.time_s = t;
        o.touchdown_error_m = (p.head<2>() - pad_xy(t)).norm();
        o.touchdown_rel_vz_mps = v.z() - deck.vz(t);
        o.touchdown_height_m = h_true;
        o.touchdown_tilt_rad = std::max(std::abs(deck.roll(t)), std::abs(deck.pitch(t)));
      }
    }
  }
  o.aborts = seq.landing().aborts();
  o.log = mergedRecord(seq.landing());
  o.time_in = seq.landing().timeInStates();
  o.gave_up = seq.landing().gaveUp();
  for (const auto& tr : seq.landing().log()) o.visited[static_cast<std::size_t>(tr.to)] = true;
  return o;
}

}  // namespace deckland_test
