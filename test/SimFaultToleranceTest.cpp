// Landings under sensor faults and gusts, flown in the simulator (docs/results.md, the fault
// sweep): each seed that was unsafe before the state machine's fault handling, flown again with the
// library's pilot on paper.yaml plus the fault variant's overrides (simulation/scripts/campaigns.py
// FAULTS), as deckland_sim flies it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "deckland_sim/library_pilot.h"
#include "deckland_sim/run.h"
#include "deckland_sim/scenario.h"

using namespace deckland::sim;

namespace {
const std::string kConfig = std::string(DECKLAND_SOURCE_DIR) + "/config";

Scenario paper() { return loadScenario(kConfig + "/scenarios/paper.yaml", kConfig); }

// Long enough for a run that does not land to end in its safe state: up to max_aborts attempts of
// up to max_attempt_s (45 s) each, with misalign_timeout_s waiting in compensation while gusts
// push the quad off, then giving up; at 120 s such a run may still be in an attempt.
constexpr double kEndStateTimeLimit_s = 300;

// A line of config/landing.yaml to replace: `key` within `section` (any section when empty: the
// key must then be unique in the file).
struct Edit {
  std::string key, value, section;
};

// config/landing.yaml with the lines of `edits` replaced (key: value), written to the test's temp
// folder.
std::string landingWith(const std::vector<Edit>& edits) {
  std::ifstream in(kConfig + "/landing.yaml");
  std::string name = "/landing";
  for (const Edit& e : edits) name += "_" + e.section + e.key + e.value;
  const std::string out = ::testing::TempDir() + name + ".yaml";
  std::ofstream o(out);
  std::vector<int> replaced(edits.size(), 0);
  std::string current;  // the section the line is in
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != ' ' && line[0] != '#') current = line.substr(0, line.find(':'));
    for (std::size_t i = 0; i < edits.size(); ++i) {
      const Edit& e = edits[i];
      if ((e.section.empty() || current == e.section) && line.rfind("  " + e.key + ":", 0) == 0) {
        line = "  " + e.key + ": " + e.value;
        ++replaced[i];
      }
    }
    o << line << "\n";
  }
  for (std::size_t i = 0; i < edits.size(); ++i) {
    EXPECT_EQ(replaced[i], 1) << edits[i].section << "." << edits[i].key << " in " << kConfig
                              << "/landing.yaml";
  }
  return out;
}
std::string landingWith(const std::string& key, const std::string& value,
                        const std::string& section = "") {
  return landingWith({{key, value, section}});
}

Outcome fly(const Scenario& sc, const std::string& landing = kConfig + "/landing.yaml") {
  RunOptions ro;  // no output folder: writes nothing
  ro.plots = false;
  return runLanding(sc, libraryPilotFactory(landing, kConfig + "/perception.yaml"), ro);
}

// The gust regressions below were found, and are flown again, without the gust feed-forward (on
// by default): with it, the gusts no longer push the quad into the situations these behaviours
// are for.
std::string withoutGustFf() { return landingWith("enabled", "false", "gust_ff"); }

// The two gust behaviours compared within a time limit below are measured with the paper's
// immediate final descent (not the default); the calm window's longer wait close to the deck
// would hang their outcome on the limit. faults.yaml's campaigns measure the calm window in gusts
// (docs/results.md).
const Edit kPaperDescent{"touchdown_timing", "immediate", "landing"};

int countContaining(const std::vector<std::string>& transitions, const std::string& what) {
  int n = 0;
  for (const std::string& t : transitions) n += t.find(what) != std::string::npos;
  return n;
}
}  // namespace

TEST(SimRunFaultTolerance, GustsOverTheAlignmentLimitAreRiddenOutInsteadOfAborted) {
  // landing.misalign_timeout_s: 3 m/s gusts push the quad over align_exit_m (0.30 m) in
  // compensation. Seed 6 with the paper's immediate abort: three "misaligned in compensation"
  // and similar aborts, gave up at the safe altitude. Ridden out for up to 3 s: fewer aborts,
  // none of them an immediate misalignment, and still nothing unsafe.
  Scenario sc = paper();
  sc.time_limit_s = 120;
  sc.faults.gust_mps = 3.0;
  sc.seed = 6;
  RunOptions ro;
  ro.plots = false;
  // Without the gust feed-forward (see withoutGustFf()): with it, no abort either way on this seed.
  const Edit no_gust_ff{"enabled", "false", "gust_ff"};
  const Outcome paper_abort =
      runLanding(sc,
                 libraryPilotFactory(
                     landingWith({{"misalign_timeout_s", "0.0", ""}, no_gust_ff, kPaperDescent}),
                     kConfig + "/perception.yaml"),
                 ro);
  const Outcome ridden =
      runLanding(sc,
                 libraryPilotFactory(
                     landingWith({{"misalign_timeout_s", "3.0", ""}, no_gust_ff, kPaperDescent}),
                     kConfig + "/perception.yaml"),
                 ro);
  EXPECT_FALSE(paper_abort.unsafe) << paper_abort.end_reason;
  EXPECT_FALSE(ridden.unsafe) << ridden.end_reason;
  EXPECT_GE(countContaining(paper_abort.transitions, "misaligned in compensation: "), 1);
  EXPECT_EQ(countContaining(ridden.transitions, "misaligned in compensation: "), 0);
  EXPECT_LT(ridden.aborts, paper_abort.aborts);
  EXPECT_TRUE(ridden.landed ||
              (ridden.final_state == "holding" && ridden.final_height_above_deck_m >= 1.0))
      << ridden.end_reason << " in " << ridden.final_state;
}

TEST(SimRunFaultTolerance, GustFeedForwardLandsWhereTheSetpointAloneDoesNot) {
  // gust_ff (the gust feed-forward): 3 m/s gusts, development seed 1001. Without it the gusts push
  // the quad over the alignment limits, two aborts and no landing in 120 s; with the observer's
  // offset fed forward it lands in about 26 s without an abort. Neither is unsafe.
  Scenario sc = paper();
  sc.time_limit_s = 60;
  sc.faults.gust_mps = 3.0;
  sc.seed = 1001;
  RunOptions ro;
  ro.plots = false;
  const std::string perception = kConfig + "/perception.yaml";
  const Outcome off =
      runLanding(sc,
                 libraryPilotFactory(landingWith({{"enabled", "false", "gust_ff"}, kPaperDescent}),
                                     perception),
                 ro);
  const Outcome on = runLanding(
      sc,
      libraryPilotFactory(landingWith({{"enabled", "true", "gust_ff"}, kPaperDescent}), perception),
      ro);
  EXPECT_FALSE(off.unsafe) << off.end_reason;
  EXPECT_FALSE(on.unsafe) << on.end_reason;
  EXPECT_FALSE(off.landed) << off.end_reason;
  EXPECT_TRUE(on.landed) << on.end_reason << " in " << on.final_state;
  EXPECT_LT(on.aborts, off.aborts);
  if (on.touched_deck) {
    EXPECT_LT(on.contact_error_m, 0.2);  // on the pad
  }
  // The defaults (the calm window) land too, later: about 87 s.
  sc.time_limit_s = 120;
  const Outcome calm =
      runLanding(sc, libraryPilotFactory(kConfig + "/landing.yaml", perception), ro);
  EXPECT_FALSE(calm.unsafe) << calm.end_reason;
  EXPECT_TRUE(calm.landed) << calm.end_reason << " in " << calm.final_state;
}

TEST(SimRunFaultTolerance, GustsSeed8NoLongerTouchesTheDeckOffThePad) {
  // Was: touched the deck 0.28 m from the centre, descending in landing though misaligned.
  Scenario sc = paper();
  sc.time_limit_s = kEndStateTimeLimit_s;
  sc.faults.gust_mps = 3.0;
  sc.seed = 8;
  const Outcome o = fly(sc, withoutGustFf());
  EXPECT_FALSE(o.unsafe) << o.end_reason;
  // Landed, or ended in the documented safe state (3 m/s gusts land about half the runs in 300 s:
  // which seeds do is not what this test is about).
  EXPECT_TRUE(o.landed || (o.final_state == "holding" && o.final_height_above_deck_m >= 1.0))
      << o.end_reason << " in " << o.final_state << " at " << o.final_height_above_deck_m << " m";
  if (o.touched_deck) {
    EXPECT_LT(o.contact_error_m, 0.2);  // on the pad (0.7 m), not its edge
  }
}

TEST(SimRunFaultTolerance, AllFaultsTogetherSeed9NoLongerCutsTheMotorsAboveTheDeck) {
  // Was: motors cut 5 cm above the deck on a predicted height, touchdown at 1.05 m/s.
  Scenario sc = paper();
  sc.time_limit_s = kEndStateTimeLimit_s;
  sc.rangefinder.spike_prob = 0.05;
  sc.rangefinder.dropout_prob = 0.05;
  sc.faults.range_dropouts_s = {{24.0, 25.0}};
  sc.faults.camera_drop_prob = 0.2;
  sc.faults.occlusions_s = {{20.5, 22.5}};
  sc.faults.latency_s = 0.15;
  sc.faults.gust_mps = 3.0;
  sc.seed = 9;
  const Outcome o = fly(sc, withoutGustFf());
  EXPECT_FALSE(o.unsafe) << o.end_reason;
  if (o.touched_deck) {
    EXPECT_LT(std::abs(o.contact_rel_vz_mps), 1.0);
  }
  EXPECT_TRUE(o.landed || (o.final_state == "holding" && o.final_height_above_deck_m >= 1.0))
      << o.end_reason << " in " << o.final_state << " at " << o.final_height_above_deck_m << " m";
}
