// Regression runs of the fault sweep's failures (issue 6, docs/results.md "Fault fixes"): each
// seed that was unsafe, flown again with the library's pilot on paper.yaml plus the fault
// variant's overrides (simulation/scripts/campaigns.py FAULTS), as deckland_sim flies it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "deckland_sim/library_pilot.h"
#include "deckland_sim/run.h"
#include "deckland_sim/scenario.h"

using namespace deckland::sim;

namespace {
const std::string kConfig = std::string(DECKLAND_SOURCE_DIR) + "/config";

Scenario paper() { return loadScenario(kConfig + "/scenarios/paper.yaml", kConfig); }

Outcome fly(const Scenario& sc) {
  RunOptions ro;  // no output folder: writes nothing
  ro.plots = false;
  return runLanding(sc, libraryPilotFactory(kConfig + "/landing.yaml", kConfig + "/perception.yaml"),
                    ro);
}
}  // namespace

TEST(SimRunFaultFixes, GustsSeed8NoLongerTouchesTheDeckOffThePad) {
  // Was: touched the deck 0.28 m from the centre, descending in landing though misaligned.
  Scenario sc = paper();
  sc.time_limit_s = 120;
  sc.faults.gust_mps = 3.0;
  sc.seed = 8;
  const Outcome o = fly(sc);
  EXPECT_FALSE(o.unsafe) << o.end_reason;
  // Landed, or ended in the documented safe state (3 m/s gusts land 3 runs in 10: which seeds do
  // is not what this test is about).
  EXPECT_TRUE(o.landed || (o.final_state == "holding" && o.final_height_above_deck_m >= 1.0))
      << o.end_reason << " in " << o.final_state << " at " << o.final_height_above_deck_m << " m";
  if (o.touched_deck) {
    EXPECT_LT(o.contact_error_m, 0.2);  // on the pad (0.7 m), not its edge
  }
}

TEST(SimRunFaultFixes, AllFaultsTogetherSeed9NoLongerCutsTheMotorsAboveTheDeck) {
  // Was: motors cut 5 cm above the deck on a predicted height, touchdown at 1.05 m/s.
  Scenario sc = paper();
  sc.time_limit_s = 120;
  sc.rangefinder.spike_prob = 0.05;
  sc.rangefinder.dropout_prob = 0.05;
  sc.faults.range_dropouts_s = {{24.0, 25.0}};
  sc.faults.camera_drop_prob = 0.2;
  sc.faults.occlusions_s = {{20.5, 22.5}};
  sc.faults.latency_s = 0.15;
  sc.faults.gust_mps = 3.0;
  sc.seed = 9;
  const Outcome o = fly(sc);
  EXPECT_FALSE(o.unsafe) << o.end_reason;
  if (o.touched_deck) {
    EXPECT_LT(std::abs(o.contact_rel_vz_mps), 1.0);
  }
  EXPECT_TRUE(o.landed || (o.final_state == "holding" && o.final_height_above_deck_m >= 1.0))
      << o.end_reason << " in " << o.final_state << " at " << o.final_height_above_deck_m << " m";
}
