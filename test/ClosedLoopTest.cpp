// One closed loop, end to end: a mission file, the sequencer and the landing state machine, the
// range filter, and an idealised point-mass vehicle (first-order tracking of the position
// setpoint) over a sinusoidally heaving, rolling, pitching deck. No rendering, no physics engine:
// the test synthesises noisy PadObservations and range readings from its own truth. It checks the
// logic end to end; it does not replace the simulator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <random>

#include "deckland/guidance/mission.h"
#include "deckland/guidance/params.h"
#include "deckland/range_filter.h"

using deckland::GuidanceInput;
using deckland::LandingConfig;
using deckland::LandingState;
using deckland::MissionSequencer;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

struct Sea {
  double omega_radps = 0.8;     // main heave frequency
  double heave_pp_m = 0.5;      // peak to peak (two components summing to it)
  double tilt_amp_rad = 3.0 * M_PI / 180;
  double vessel_speed_mps = 0.0;  // along +x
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
    return 0.3 * a * w * std::cos(w * t + phase) + 0.2 * a * 1.6 * w * std::cos(1.6 * w * t + 2 * phase);
  }
  double roll(double t) const { return sea.tilt_amp_rad * std::sin(0.9 * sea.omega_radps * t + 1); }
  double pitch(double t) const { return sea.tilt_amp_rad * std::sin(1.1 * sea.omega_radps * t); }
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
  int aborts = 0;
  std::array<double, deckland::kLandingStateCount> time_in{};
  std::array<bool, deckland::kLandingStateCount> visited{};
  bool gave_up = false;
};

Outcome fly(const std::string& mission_path, const Vector3d& start, const Sea& sea,
            const Vector2d& pad_start, unsigned seed, LandingConfig cfg, double limit_s = 240) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Deck deck;
  deck.sea = sea;
  deck.phase = 2 * M_PI * u01(rng);
  auto pad_xy = [&](double t) -> Vector2d { return pad_start + deck.xy(t); };

  MissionSequencer seq(deckland::loadMission(mission_path), cfg);
  deckland::RangeFilter filter(cfg.range_filter);

  const double dt = 0.005, tau = 0.5;          // integration step, vehicle time constant
  const double control_period = 0.02, camera_period = 1.0 / 30, range_period = 1.0 / 30;
  const double camera_latency = 0.03;
  double next_control = 0, next_camera = 0, next_range = 0, next_gps = 0;
  GuidanceInput in;
  in.vehicle.position_w = start;
  Vector3d p = start, v = Vector3d::Zero(), sp = start;
  std::deque<deckland::PadObservation> in_flight;
  std::deque<deckland::PadEstimate> in_flight_cam;
  // A downward camera: optical z = -body z, image x = -body y, image y = -body x.
  in.bMc.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  Outcome o;
  bool cut = false;
  for (double t = 0; t < limit_s && !cut; t += dt) {
    // Vehicle: first-order tracking of the position setpoint, on the ground until it lifts.
    v = (sp - p) / tau;
    p += v * dt;
    const double h_true = p.z() - deck.z(t);
    const bool over_deck = (p.head<2>() - pad_xy(t)).norm() < 0.35;
    if (over_deck && t > 1) o.min_height_before_cut_m = std::min(o.min_height_before_cut_m, h_true);

    // Camera: pad seen from up to ~4.5 m, within a cone of the field of view.
    if (t >= next_camera) {
      next_camera += camera_period;
      const Vector2d e = pad_xy(t) - p.head<2>();
      const bool visible = h_true > 0.05 && h_true < 4.6 && e.norm() < 0.7 * h_true + 0.3;
      if (visible) {
        deckland::PadObservation obs;
        obs.stamp_s = t;
        obs.valid = true;
        obs.position_w = Vector3d(pad_xy(t).x() + 0.01 * n01(rng), pad_xy(t).y() + 0.01 * n01(rng),
                                  deck.z(t) + 0.01 * n01(rng));
        obs.deck_roll_rad = deck.roll(t) + 0.005 * n01(rng);
        obs.deck_pitch_rad = deck.pitch(t) + 0.005 * n01(rng);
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
      if (r >= cfg.range_filter.max_range_m || r <= 0) r = r <= 0 ? 0.0 : cfg.range_filter.max_range_m;
      const double draw = u01(rng);
      if (draw < 0.02) r += 0.5 + u01(rng);
      if (draw > 0.98) r = 0.0;  // no echo
      filter.update(t, r);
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
      sp = out.setpoint.position_w;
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
  if (std::getenv("DECKLAND_CLOSED_LOOP_LOG")) {
    for (const auto& tr : seq.landing().log()) {
      std::printf("%8.2f %s -> %s: %s\n", tr.stamp_s, deckland::toString(tr.from),
                  deckland::toString(tr.to), tr.reason.c_str());
    }
    std::printf("landed %d at %.2f s, error %.3f m, rel vz %.3f m/s, h %.3f m, min h %.3f m\n",
                o.landed, o.time_s, o.touchdown_error_m, o.touchdown_rel_vz_mps,
                o.touchdown_height_m, o.min_height_before_cut_m);
  }
  o.time_in = seq.landing().timeInStates();
  o.gave_up = seq.landing().gaveUp();
  for (const auto& tr : seq.landing().log()) o.visited[static_cast<std::size_t>(tr.to)] = true;
  return o;
}

double timeIn(const Outcome& o, LandingState s) { return o.time_in[static_cast<std::size_t>(s)]; }

const std::string kMission = DECKLAND_SOURCE_DIR "/config/land.mission";
const std::string kConfig = DECKLAND_SOURCE_DIR "/config/landing.yaml";

void expectSafeTouchdown(const Outcome& o, const LandingConfig& cfg) {
  ASSERT_TRUE(o.landed);
  EXPECT_LT(o.touchdown_error_m, cfg.landing.touchdown_align_m + 0.03);
  EXPECT_LT(o.touchdown_height_m, cfg.landing.cut_height_m + 0.05);
  EXPECT_LT(std::abs(o.touchdown_rel_vz_mps), cfg.landing.max_touchdown_speed_mps + 0.1);
  EXPECT_LT(o.touchdown_tilt_rad, cfg.landing.max_deck_roll_rad + 0.02);
  // Never touched the deck before the motor cut.
  EXPECT_GT(o.min_height_before_cut_m, 0.0);
}

}  // namespace

struct LoopCase {
  unsigned seed;
  double omega_radps;
  double tilt_deg;
  double vessel_speed_mps;
  deckland::HorizontalLaw law;
};
void PrintTo(const LoopCase& c, std::ostream* os) {
  *os << "seed " << c.seed << ", omega " << c.omega_radps << " rad/s, tilt " << c.tilt_deg
      << " deg, vessel " << c.vessel_speed_mps << " m/s, law " << deckland::toString(c.law);
}

class ClosedLoop : public ::testing::TestWithParam<LoopCase> {};

TEST_P(ClosedLoop, LandsFromTheDefaultMission) {
  const LoopCase c = GetParam();
  LandingConfig cfg = deckland::loadLandingConfig(kConfig);
  cfg.landing.horizontal_law = c.law;
  Sea sea;
  sea.omega_radps = c.omega_radps;
  sea.tilt_amp_rad = c.tilt_deg * M_PI / 180;
  sea.vessel_speed_mps = c.vessel_speed_mps;
  // The simulator's defaults: quad at [-6, 4, 0], pad at [0, 0], deck 0.5 m.
  const Outcome o = fly(kMission, Vector3d(-6, 4, 0), sea, Vector2d(0, 0), c.seed, cfg);
  expectSafeTouchdown(o, cfg);
  for (LandingState s : {LandingState::kHolding, LandingState::kDescending,
                         LandingState::kCompensation, LandingState::kLanding}) {
    EXPECT_TRUE(o.visited[static_cast<std::size_t>(s)]) << deckland::toString(s);
    EXPECT_GT(timeIn(o, s), 0.0) << deckland::toString(s);
  }
  EXPECT_LT(o.time_s, 200.0);
}

INSTANTIATE_TEST_SUITE_P(
    SeaStates, ClosedLoop,
    ::testing::Values(LoopCase{1, 0.4, 3, 0.0, deckland::HorizontalLaw::kPi},
                      LoopCase{2, 0.8, 3, 0.0, deckland::HorizontalLaw::kPi},
                      LoopCase{3, 1.3, 3, 0.0, deckland::HorizontalLaw::kPi},
                      LoopCase{4, 1.3, 6, 0.0, deckland::HorizontalLaw::kPi},
                      LoopCase{5, 0.8, 3, 0.5, deckland::HorizontalLaw::kPi},
                      LoopCase{6, 1.0, 3, 0.0, deckland::HorizontalLaw::kPi},
                      LoopCase{7, 0.6, 4, 0.3, deckland::HorizontalLaw::kPi},
                      LoopCase{8, 0.8, 3, 0.0, deckland::HorizontalLaw::kPbvs},
                      LoopCase{9, 1.3, 3, 0.0, deckland::HorizontalLaw::kPbvs},
                      LoopCase{10, 0.6, 3, 0.3, deckland::HorizontalLaw::kPbvs}));

TEST(ClosedLoopSearch, FindsAPadAwayFromItsApproximatePosition) {
  // The mission's guess is 6 m off: initialization sees nothing, inspection finds the pad.
  const std::string path = ::testing::TempDir() + "/search.mission";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("takeoff 2.0\nclimb 4.5\nland 5 3\n", f);  // the pad is at 0 0
    std::fclose(f);
  }
  const LandingConfig cfg = deckland::loadLandingConfig(kConfig);
  const Outcome o = fly(path, Vector3d(8, 6, 0), Sea{}, Vector2d(0, 0), 21, cfg);
  expectSafeTouchdown(o, cfg);
  EXPECT_TRUE(o.visited[static_cast<std::size_t>(LandingState::kInspection)]);
  EXPECT_GT(timeIn(o, LandingState::kInspection), 0.0);
}

TEST(ClosedLoopRoughSea, NeverLandsOnADeckTooTiltedAndGivesUp) {
  // Roll and pitch of 12 degrees, never under the 5 degree limit for long: every attempt times
  // out or is refused, no motor cut, and after max_aborts it holds at the safe altitude.
  const LandingConfig cfg = deckland::loadLandingConfig(kConfig);
  Sea sea;
  sea.tilt_amp_rad = 12.0 * M_PI / 180;
  sea.omega_radps = 1.3;
  const Outcome o = fly(kMission, Vector3d(-6, 4, 0), sea, Vector2d(0, 0), 31, cfg, 400);
  EXPECT_FALSE(o.landed);
  EXPECT_TRUE(o.gave_up);
  EXPECT_EQ(o.aborts, cfg.landing.max_aborts);
  EXPECT_GT(o.min_height_before_cut_m, 0.0);
}
