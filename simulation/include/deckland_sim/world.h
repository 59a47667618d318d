#pragma once
/// \file
/// \brief The Bullet world: the sea (a static plane at z = 0), the deck (a kinematic body following
/// SeaMotion) and the quad (a dynamic rigid body flown by the Autopilot model on the state it is
/// given), with touchdown and crash detection from Bullet's contacts.
///
/// Fixed physics step (Scenario::physics_rate_hz), independent of the camera, rangefinder and
/// control rates: the caller steps the world and samples sensors at their own times. Bodies are
/// created in order (sea, deck, quad) and destroyed in reverse.

#include <Eigen/Geometry>

#include <memory>
#include <random>

#include "deckland/types.h"
#include "deckland_sim/airframe.h"
#include "deckland_sim/autopilot.h"
#include "deckland_sim/rangefinder.h"
#include "deckland_sim/scenario.h"
#include "deckland_sim/sea.h"
#include "deckland_sim/turbulence.h"

namespace deckland::sim {

/// Geometry of the IRIS-class quad: base_link at the centre of the body.
struct QuadGeometry {
  static constexpr double kGearDepth_m = 0.12;     ///< base_link to the bottom of the feet
  static constexpr double kGearHalfSpan_m = 0.10;  ///< feet at (+-span, +-span)
  static constexpr double kFootRadius_m = 0.015;
  static constexpr double kArmHalfSpan_m = 0.25;  ///< rotors' extent
  /// 3DR IRIS inertia (PX4's iris model), kg m^2.
  static Eigen::Vector3d inertia() { return {0.029125, 0.029125, 0.055225}; }
};

/// What the contacts between the quad and the world told, ground truth.
struct ContactReport {
  bool touched_deck = false;           ///< a first contact with the deck happened
  double touchdown_time_s = 0;         ///< time of that first contact
  double touchdown_rel_vz_mps = 0;     ///< quad minus deck vertical velocity at the contact points
  double touchdown_error_m = 0;        ///< horizontal distance base_link - pad centre (pad frame)
  double touchdown_deck_tilt_deg = 0;  ///< angle between the deck normal and the world's up
  bool touchdown_off_pad = false;      ///< a foot touched outside the pad extent
  bool motors_cut_at_touchdown = false;
  bool hard_contact = false;         ///< something other than a foot touched the deck
  bool tipped = false;               ///< in contact with the deck while tilted over 45 deg
  bool hit_sea = false;              ///< touched the sea / ground after lift-off
  double first_problem_time_s = -1;  ///< when the first unsafe event happened (-1: none)
  bool on_deck_now = false;          ///< feet in contact with the deck at the last step
  bool on_ground_now = false;
};

/// Ground truth of the simulated world.
struct WorldTruth {
  double t_s = 0;
  QuadTruth quad;
  DeckState deck;
};

class World {
 public:
  /// \param pad_half_size_m half extent of the pad (x, y), for "off the pad"
  World(const Scenario& scenario, const SeaMotion& sea, const Eigen::Vector2d& pad_half_size_m);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Advance one physics step with this setpoint reaching the autopilot, which controls on
  /// `estimate` (its navigation estimate, navigation.h) while the physics moves the true body.
  void step(const Setpoint& sp, const QuadState& estimate);
  /// The same with the autopilot on the ground truth (tests, benches).
  void step(const Setpoint& sp);

  double time() const { return t_; }
  double dt() const { return dt_; }
  WorldTruth truth() const;
  const ContactReport& contacts() const { return report_; }
  Autopilot& autopilot() { return autopilot_; }
  /// The wind the quad feels now (steady plus gust plus turbulence), m/s.
  Eigen::Vector3d wind() const { return wind_; }

  /// Put the quad at a pose with a velocity (tests and scripted starts); counts as lifted off
  /// when above its start.
  void placeQuad(const Eigen::Isometry3d& wMb, const Eigen::Vector3d& velocity_w);

  /// First hit of a ray from `from_w` to `to_w` against the deck and the sea (never the quad):
  /// its distance (negative when nothing is hit) and the surface's normal there.
  RayHit rayHit(const Eigen::Vector3d& from_w, const Eigen::Vector3d& to_w) const;

 private:
  struct Bullet;
  void processContacts();

  Scenario sc_;
  const SeaMotion& sea_;
  Eigen::Vector2d pad_half_;
  double t_ = 0, dt_;
  std::unique_ptr<Bullet> b_;
  Autopilot autopilot_;
  Airframe airframe_;  ///< the run's true airframe (the autopilot flies on sc_.quad)
  ContactReport report_;
  bool lifted_off_ = false;
  WorldTruth pre_step_;
  DeckState deck_now_;  ///< sea_.at(t_), computed once a step
  std::mt19937_64 rng_;
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero(), wind_ = Eigen::Vector3d::Zero();
  std::unique_ptr<DrydenTurbulence> turbulence_;  ///< turbulence.model dryden, else none
};

}  // namespace deckland::sim
