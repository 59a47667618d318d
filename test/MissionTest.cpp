// Missions: the text format, its refusals, and the sequencer.
#include <gtest/gtest.h>

#include <cmath>

#include "deckland/guidance/mission.h"
#include "deckland/input_error.h"

using deckland::GuidanceInput;
using deckland::LandingConfig;
using deckland::Mission;
using deckland::MissionSequencer;
using deckland::TaskType;
using Eigen::Vector2d;
using Eigen::Vector3d;

TEST(MissionParse, ShippedDefaultMission) {
  const Mission m = deckland::loadMission(DECKLAND_SOURCE_DIR "/config/land.mission");
  ASSERT_EQ(m.tasks.size(), 4u);
  EXPECT_EQ(m.tasks[0].type, TaskType::kTakeoff);
  EXPECT_EQ(m.tasks[1].type, TaskType::kClimb);
  EXPECT_EQ(m.tasks[2].type, TaskType::kCruise);
  EXPECT_EQ(m.tasks[3].type, TaskType::kLand);
  EXPECT_TRUE(m.tasks[3].has_xy);
  EXPECT_EQ(m.tasks[3].xy_w, Vector2d(0, 0));
  // The land task is at the maximum tracking altitude above the simulator's 0.5 m deck.
  EXPECT_DOUBLE_EQ(m.tasks[2].z_m, 0.5 + LandingConfig{}.landing.max_tracking_altitude_m);
}

TEST(MissionParse, TheArchitectureExample) {
  const Mission m = deckland::parseMission(
      "# the paper's tasks\n"
      "takeoff 3.0          # take off to 3 m\n"
      "climb 5.0            # climb to 5 m\n"
      "\n"
      "cruise 10 -4 5 1.5   # fly to x y z (map frame) at 1.5 m/s\n"
      "descend 3.0          # descend to 3 m\n"
      "land 0 0\n",
      "a.mission");
  ASSERT_EQ(m.tasks.size(), 5u);
  EXPECT_EQ(m.source, "a.mission");
  EXPECT_DOUBLE_EQ(m.tasks[0].z_m, 3.0);
  EXPECT_EQ(m.tasks[0].line, 2);
  EXPECT_DOUBLE_EQ(m.tasks[1].z_m, 5.0);
  EXPECT_EQ(m.tasks[2].xy_w, Vector2d(10, -4));
  EXPECT_DOUBLE_EQ(m.tasks[2].z_m, 5.0);
  EXPECT_DOUBLE_EQ(m.tasks[2].speed_mps, 1.5);
  EXPECT_EQ(m.tasks[2].line, 5);
  EXPECT_DOUBLE_EQ(m.tasks[3].z_m, 3.0);
  EXPECT_EQ(m.tasks[4].type, TaskType::kLand);
  EXPECT_EQ(m.tasks[4].line, 7);
  // land without x y: from where the quad is.
  const Mission here = deckland::parseMission("land\n");
  ASSERT_EQ(here.tasks.size(), 1u);
  EXPECT_FALSE(here.tasks[0].has_xy);
}

struct BadMission {
  const char* name;
  const char* text;
  const char* message;  // the whole what()
};
void PrintTo(const BadMission& c, std::ostream* os) { *os << c.name; }

class MissionRefuses : public ::testing::TestWithParam<BadMission> {};

TEST_P(MissionRefuses, WithFileLineAndWhatWasExpected) {
  try {
    deckland::parseMission(GetParam().text, "m.mission");
    FAIL() << "accepted: " << GetParam().text;
  } catch (const deckland::InputError& e) {
    EXPECT_EQ(std::string(e.what()), GetParam().message);
  }
}

INSTANTIATE_TEST_SUITE_P(
    EachKind, MissionRefuses,
    ::testing::Values(
        BadMission{
            "unknown_task", "takeoff 2\nfly 1 2\n",
            "m.mission:2: expected a task (takeoff, climb, cruise, descend, land), got 'fly'"},
        BadMission{"missing_height", "takeoff\n",
                   "m.mission:1: expected 'takeoff Z' (one height in metres), got 0 values"},
        BadMission{"extra_value", "# c\nclimb 3 4\n",
                   "m.mission:2: expected 'climb Z' (one height in metres), got 2 values"},
        BadMission{"not_a_number", "takeoff high\n",
                   "m.mission:1: expected a height in metres for Z of 'takeoff Z', got 'high'"},
        BadMission{"unit_glued", "takeoff 3m\n",
                   "m.mission:1: expected a height in metres for Z of 'takeoff Z', got '3m'"},
        BadMission{"nan", "takeoff nan\n",
                   "m.mission:1: expected a height in metres for Z of 'takeoff Z', got 'nan'"},
        BadMission{"negative_height", "takeoff -1\n",
                   "m.mission:1: expected a height in (0, 1000] m for Z of 'takeoff Z', got -1"},
        BadMission{"cruise_count", "takeoff 2\ncruise 1 2 3\n",
                   "m.mission:2: expected 'cruise X Y Z V' (target in metres, speed in m/s), got 3 "
                   "values"},
        BadMission{"cruise_bad_x", "cruise x 2 3 1\n",
                   "m.mission:1: expected a number in metres for X of 'cruise X Y Z V', got 'x'"},
        BadMission{"cruise_zero_speed", "cruise 1 2 3 0\n",
                   "m.mission:1: expected a speed in (0, 20] m/s for V of 'cruise X Y Z V', got 0"},
        BadMission{
            "cruise_low", "cruise 1 2 0 1\n",
            "m.mission:1: expected a height in (0, 1000] m for Z of 'cruise X Y Z V', got 0"},
        BadMission{"land_one_value", "land 3\n",
                   "m.mission:1: expected 'land' or 'land X Y' (approximate pad position in "
                   "metres), got 1 values"},
        BadMission{"land_bad_y", "land 3 y\n",
                   "m.mission:1: expected a number in metres for Y of 'land X Y', got 'y'"},
        BadMission{"takeoff_not_first", "climb 3\ntakeoff 2\n",
                   "m.mission:2: expected 'takeoff' only as the first task (the quad is already "
                   "flying)"},
        BadMission{"climb_down", "takeoff 3\nclimb 2\n",
                   "m.mission:2: expected a height above the previous task's 3 m for 'climb Z' "
                   "(use descend)"},
        BadMission{"descend_up", "takeoff 3\ncruise 1 1 4 1\ndescend 5\n",
                   "m.mission:3: expected a height below the previous task's 4 m for 'descend Z' "
                   "(use climb)"},
        BadMission{"after_land", "land 0 0\n\nclimb 3\n",
                   "m.mission:3: expected no task after 'land' (line 1 ends the mission), got "
                   "'climb'"},
        BadMission{"empty", "", "m.mission: expected at least one task"},
        BadMission{"only_comments", "# nothing\n   \n# here\n",
                   "m.mission: expected at least one task"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(MissionParse, MissingFile) {
  try {
    deckland::loadMission("/nonexistent/x.mission");
    FAIL();
  } catch (const deckland::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/x.mission: cannot open the mission file");
  }
}

// --- sequencer
// -------------------------------------------------------------------------------------

namespace {
// First-order vehicle (tau 0.5 s) stepped at 50 Hz.
struct Flyer {
  GuidanceInput in;
  double t = 0;
  deckland::MissionOutput step(MissionSequencer& seq) {
    t += 0.02;
    in.stamp_s = t;
    in.vehicle.stamp_s = t;
    auto out = seq.step(in);
    const Vector3d v = (out.setpoint.position_w - in.vehicle.position_w) / 0.5;
    in.vehicle.velocity_w = v;
    in.vehicle.position_w += v * 0.02;
    return out;
  }
};
}  // namespace

TEST(MissionSequencer, RunsTheTasksInOrderThenHandsOverToLanding) {
  const Mission m = deckland::parseMission(
      "takeoff 2\nclimb 4\ncruise 6 -2 4 1.5\ndescend 3.5\nland 6 -3\n", "s.mission");
  MissionSequencer seq(m, LandingConfig{});
  Flyer f;
  f.in.vehicle.position_w = Vector3d(0, 0, 0);
  std::vector<std::string> phases;
  Vector3d prev_sp = Vector3d::Zero();
  bool have_prev = false;
  for (int k = 0; k < 5000 && !seq.landing().started(); ++k) {
    const auto out = f.step(seq);
    if (phases.empty() || phases.back() != out.phase) phases.push_back(out.phase);
    if (out.phase == "cruise" && have_prev) {
      // The cruise setpoint moves at the task's speed at most.
      EXPECT_LE((out.setpoint.position_w - prev_sp).norm(), 1.5 * 0.02 + 1e-9);
    }
    if (out.phase == "takeoff" || out.phase == "climb") {
      EXPECT_NEAR(out.setpoint.position_w.head<2>().norm(), 0.0, 1e-12);  // straight up
    }
    prev_sp = out.setpoint.position_w;
    have_prev = true;
    EXPECT_FALSE(out.setpoint.motor_cut);
  }
  // The step that starts land already runs the state machine (phase: its state).
  const std::vector<std::string> expected = {"takeoff", "climb", "cruise", "descend",
                                             "initialization"};
  EXPECT_EQ(phases, expected);
  ASSERT_TRUE(seq.landing().started());
  EXPECT_EQ(seq.taskIndex(), 4u);
  // Each task was completed where it says: the descend ended at 3.5 m near (6, -2).
  EXPECT_NEAR(f.in.vehicle.position_w.z(), 3.5, LandingConfig{}.mission.altitude_tolerance_m);
  EXPECT_NEAR((f.in.vehicle.position_w.head<2>() - Vector2d(6, -2)).norm(), 0.0,
              LandingConfig{}.mission.position_tolerance_m);
  // land: the state machine's output, starting in initialization above the given x y.
  const auto out = f.step(seq);
  EXPECT_TRUE(out.landing);
  EXPECT_EQ(out.phase, "initialization");
  ASSERT_TRUE(seq.landing().approximatePad().has_value());
  EXPECT_EQ(*seq.landing().approximatePad(), Vector2d(6, -3));
  EXPECT_EQ(out.setpoint.position_w, out.guidance.setpoint.position_w);
}

TEST(MissionSequencer, LiveApproximatePadReplacesTheMissionGuess) {
  MissionSequencer seq(deckland::parseMission("land 1 1\n"), LandingConfig{});
  seq.setApproximatePad(Vector2d(4, 5));  // before land starts: replaces 1 1
  Flyer f;
  f.in.vehicle.position_w = Vector3d(0, 0, 3);
  f.step(seq);
  EXPECT_EQ(*seq.landing().approximatePad(), Vector2d(4, 5));
  seq.setApproximatePad(Vector2d(4.5, 5));  // while landing runs: forwarded
  EXPECT_EQ(*seq.landing().approximatePad(), Vector2d(4.5, 5));
}

TEST(MissionSequencer, WithoutLandItHoldsAfterTheLastTask) {
  MissionSequencer seq(deckland::parseMission("takeoff 1.5\n"), LandingConfig{});
  Flyer f;
  f.in.vehicle.position_w = Vector3d(1, 2, 0);
  deckland::MissionOutput out;
  for (int k = 0; k < 1000 && !out.finished; ++k) out = f.step(seq);
  EXPECT_TRUE(out.finished);
  EXPECT_EQ(out.phase, "done");
  for (int k = 0; k < 50; ++k) out = f.step(seq);
  EXPECT_NEAR((out.setpoint.position_w - Vector3d(1, 2, 1.5)).norm(), 0.0, 1e-9);
  EXPECT_FALSE(seq.landing().started());
}

TEST(MissionSequencer, RefusesAnEmptyMission) {
  EXPECT_THROW(MissionSequencer(Mission{}, LandingConfig{}), deckland::InputError);
}
