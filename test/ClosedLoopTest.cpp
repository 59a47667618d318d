// One closed loop, end to end: a mission file, the sequencer and the landing state machine, the
// range filter, and an idealised point-mass vehicle (first-order tracking of the position
// setpoint) over a sinusoidally heaving, rolling, pitching deck. No rendering, no physics engine:
// the test synthesises noisy PadObservations and range readings from its own truth. It checks the
// logic end to end; it does not replace the simulator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ClosedLoopWorld.h"

using deckland::GuidanceInput;
using deckland::LandingConfig;
using deckland::LandingState;
using deckland::MissionSequencer;
using Eigen::Vector2d;
using Eigen::Vector3d;

using namespace deckland_test;

namespace {

double timeIn(const Outcome& o, LandingState s) { return o.time_in[static_cast<std::size_t>(s)]; }

const std::string kMission = DECKLAND_SOURCE_DIR "/config/land.mission";
const std::string kConfig = DECKLAND_SOURCE_DIR "/config/landing.yaml";

// DECKLAND_CLOSED_LOOP_LOG=1: print each run's transitions and touchdown.
void print(const Outcome& o) {
  if (!std::getenv("DECKLAND_CLOSED_LOOP_LOG")) return;
  for (const auto& tr : o.log) {
    std::printf("%8.2f %s -> %s: %s\n", tr.stamp_s, deckland::toString(tr.from),
                deckland::toString(tr.to), tr.reason.c_str());
  }
  std::printf("landed %d at %.2f s, error %.3f m, rel vz %.3f m/s, h %.3f m\n", o.landed, o.time_s,
              o.touchdown_error_m, o.touchdown_rel_vz_mps, o.touchdown_height_m);
}

void expectSafeTouchdown(const Outcome& o, const LandingConfig& cfg) {
  print(o);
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

INSTANTIATE_TEST_SUITE_P(SeaStates, ClosedLoop,
                         ::testing::Values(LoopCase{1, 0.4, 3, 0.0, deckland::HorizontalLaw::kPi},
                                           LoopCase{2, 0.8, 3, 0.0, deckland::HorizontalLaw::kPi},
                                           LoopCase{3, 1.3, 3, 0.0, deckland::HorizontalLaw::kPi},
                                           LoopCase{4, 1.3, 6, 0.0, deckland::HorizontalLaw::kPi},
                                           LoopCase{5, 0.8, 3, 0.5, deckland::HorizontalLaw::kPi},
                                           LoopCase{6, 1.0, 3, 0.0, deckland::HorizontalLaw::kPi},
                                           LoopCase{7, 0.6, 4, 0.3, deckland::HorizontalLaw::kPi},
                                           LoopCase{8, 0.8, 3, 0.0, deckland::HorizontalLaw::kPbvs},
                                           LoopCase{9, 1.3, 3, 0.0, deckland::HorizontalLaw::kPbvs},
                                           LoopCase{10, 0.6, 3, 0.3,
                                                    deckland::HorizontalLaw::kPbvs}));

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
  print(o);
  EXPECT_FALSE(o.landed);
  EXPECT_TRUE(o.gave_up);
  EXPECT_EQ(o.aborts, cfg.landing.max_aborts);
  EXPECT_GT(o.min_height_before_cut_m, 0.0);
}

// landing.range_timeout_s: a 1 s rangefinder dropout half a second into compensation. With the
// paper's immediate abort (range_timeout_s 0) every run aborts for it; held on the deck's height
// from vision and its heave model, no run does, every run lands safely and sooner, and none comes
// closer to the deck during the dropout than a safe margin. The times are compared with the
// paper's immediate final descent, whose duration does not hang on a calm window; the default
// (calm window) is flown held too, for the aborts and the safety.
TEST(ClosedLoopRangeDropout, IsHeldInCompensationInsteadOfAborting) {
  Sea sea;
  sea.range_dropout_after_compensation_s = 0.5;
  sea.range_dropout_s = 1.0;
  auto rangeAborts = [](const Outcome& o) {
    int n = 0;
    for (const auto& tr : o.log) {
      if (tr.reason.find("range stale or invalid") != std::string::npos) ++n;
    }
    return n;
  };
  for (unsigned seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    LandingConfig paper = deckland::loadLandingConfig(kConfig);
    paper.landing.touchdown_timing = deckland::TouchdownTiming::kImmediate;
    paper.landing.range_timeout_s = 0.0;
    const Outcome a = fly(kMission, Vector3d(-6, 4, 0), sea, Vector2d::Zero(), seed, paper);
    print(a);
    EXPECT_GE(rangeAborts(a), 1);
    LandingConfig held = paper;
    held.landing.range_timeout_s = 1.5;
    const Outcome b = fly(kMission, Vector3d(-6, 4, 0), sea, Vector2d::Zero(), seed, held);
    EXPECT_EQ(rangeAborts(b), 0);
    expectSafeTouchdown(b, held);
    ASSERT_LT(b.min_height_in_range_dropout_m, 1e8) << "the dropout did not happen";
    EXPECT_GT(b.min_height_in_range_dropout_m, 0.15);
    EXPECT_LT(b.time_s, a.time_s);  // the abort's climb and second approach cost time
    LandingConfig calm = deckland::loadLandingConfig(kConfig);  // the default
    ASSERT_EQ(calm.landing.range_timeout_s, 1.5);
    const Outcome c = fly(kMission, Vector3d(-6, 4, 0), sea, Vector2d::Zero(), seed, calm);
    EXPECT_EQ(rangeAborts(c), 0);
    expectSafeTouchdown(c, calm);
    ASSERT_LT(c.min_height_in_range_dropout_m, 1e8) << "the dropout did not happen";
    EXPECT_GT(c.min_height_in_range_dropout_m, 0.15);
  }
}
