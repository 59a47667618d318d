// What a campaign's runs keep (--keep), its outcomes collected into outcomes.jsonl, and the state
// of its seeds (--status), in the library and through the command.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "SimTestUtil.h"
#include "deckland_sim/campaign.h"
#include "deckland_sim/campaign_files.h"

using namespace deckland::sim;
namespace fs = std::filesystem;

namespace {
const std::string& cfg() {
  static const std::string dir = test::makeConfigDir("outputs");
  return dir;
}
std::string mission() {
  return test::writeFile(cfg() + "/quick.mission", "takeoff 1.5\nland 0 0\n");
}
// Lands (the scripted pilot on a precise GPS) or, with a time limit of 3 s, does not.
Scenario scenario(double time_limit_s) {
  return test::scenarioFromText(
      "time_limit_s: " + std::to_string(time_limit_s) + "\nrender: false\nmission: " + mission() +
          "\nquad: {start: [-3.0, 2.0, 0.0]}\nvessel: {gps_noise_m: 0.02}\n",
      cfg());
}
CampaignOptions options(const std::string& name, Keep keep) {
  CampaignOptions o;
  o.out_dir = test::tempPath("outputs_" + name);
  fs::remove_all(o.out_dir);
  o.first_seed = 1;
  o.last_seed = 2;
  o.jobs = 2;
  o.save_frames = 0;
  o.keep = keep;
  return o;
}
std::set<std::string> filesOf(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}
nlohmann::json outcome(const std::string& dir) {
  return nlohmann::json::parse(std::ifstream(dir + "/outcome.json"));
}
std::string run(const std::string& cmd) {
  const std::string out = test::tempPath("outputs_cmd.txt");
  const int rc = std::system((cmd + " > " + out + " 2>&1").c_str());
  std::ifstream in(out);
  return std::to_string(WEXITSTATUS(rc)) + ": " +
         std::string((std::istreambuf_iterator<char>(in)), {});
}
const std::string kSim = std::string(DECKLAND_TOOLS_DIR) + "/deckland_sim";
}  // namespace

TEST(CampaignOutputsTest, KeepAllKeepsTheTrajectoryAndKeepOutcomeOnlyTheOutcome) {
  CampaignOptions all = options("all", Keep::all);
  ASSERT_EQ(runCampaign(scenario(40), scriptedPilotFactory(), all).ran, 2);
  EXPECT_EQ(filesOf(seedDir(all.out_dir, 1)),
            (std::set<std::string>{"outcome.json", "trajectory.csv"}));
  CampaignOptions only = options("outcome", Keep::outcome);
  ASSERT_EQ(runCampaign(scenario(40), scriptedPilotFactory(), only).ran, 2);
  for (std::uint64_t s : {1, 2}) {
    EXPECT_EQ(filesOf(seedDir(only.out_dir, s)), (std::set<std::string>{"outcome.json"}));
    nlohmann::json a = outcome(seedDir(all.out_dir, s)), b = outcome(seedDir(only.out_dir, s));
    for (auto* o : {&a, &b}) {
      o->erase("wall_time_s");
      o->erase("real_time_factor");
    }
    EXPECT_EQ(a, b) << "seed " << s << ": what is kept changes the run";
  }
}

TEST(CampaignOutputsTest, KeepFailedKeepsTheTrajectoryOfTheRunsThatDidNotLand) {
  CampaignOptions landed = options("failed_landed", Keep::failed);
  ASSERT_EQ(runCampaign(scenario(40), scriptedPilotFactory(), landed).ran, 2);
  CampaignOptions short_runs = options("failed_short", Keep::failed);
  ASSERT_EQ(runCampaign(scenario(3), scriptedPilotFactory(), short_runs).ran, 2);
  for (std::uint64_t s : {1, 2}) {
    ASSERT_TRUE(outcome(seedDir(landed.out_dir, s))["landed"].get<bool>()) << s;
    EXPECT_EQ(filesOf(seedDir(landed.out_dir, s)), (std::set<std::string>{"outcome.json"}));
    ASSERT_FALSE(outcome(seedDir(short_runs.out_dir, s))["landed"].get<bool>()) << s;
    EXPECT_EQ(filesOf(seedDir(short_runs.out_dir, s)),
              (std::set<std::string>{"outcome.json", "trajectory.csv"}));
  }
}

TEST(CampaignOutputsTest, CollectWritesOneOutcomeALineInSeedOrder) {
  CampaignOptions o = options("collect", Keep::outcome);
  o.last_seed = 3;
  runCampaign(scenario(40), scriptedPilotFactory(), o);
  fs::remove_all(seedDir(o.out_dir, 2));
  EXPECT_EQ(collectOutcomes(o.out_dir, 1, 3), 2);
  std::ifstream in(o.out_dir + "/outcomes.jsonl");
  std::string line;
  std::vector<nlohmann::json> lines;
  while (std::getline(in, line)) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], outcome(seedDir(o.out_dir, 1)));
  EXPECT_EQ(lines[1], outcome(seedDir(o.out_dir, 3)));
  const SeedStates st = seedStates(o.out_dir, 1, 3);
  EXPECT_EQ(st.done, 2);
  EXPECT_EQ(st.missing, 1);
  EXPECT_EQ(st.running, 0);
  EXPECT_EQ(st.failed, 0);
}

TEST(CampaignOutputsTest, TheCommandKeepsCollectsAndTellsTheStatus) {
  const std::string scen = test::writeFile(cfg() + "/scenarios/outputs.yaml",
                                           "time_limit_s: 40\nrender: false\nmission: "
                                           "../quick.mission\nquad: {start: [-3.0, 2.0, 0.0]}\n");
  mission();
  const std::string out = test::tempPath("outputs_command");
  fs::remove_all(out);
  const std::string base = kSim + " --scenario " + scen + " --pilot scripted --out " + out;
  EXPECT_EQ(run(base + " --seeds 1-3 --jobs 2 --keep outcome --collect").substr(0, 2), "0:");
  EXPECT_EQ(filesOf(seedDir(out, 2)), (std::set<std::string>{"outcome.json"}));
  std::ifstream jsonl(out + "/outcomes.jsonl");
  int lines = 0;
  for (std::string l; std::getline(jsonl, l);) ++lines;
  EXPECT_EQ(lines, 3);
  fs::remove_all(seedDir(out, 3));
  EXPECT_NE(run(kSim + " --status --out " + out).find(out + ": seeds 1-3: 2 done ("),
            std::string::npos);
  EXPECT_NE(run(kSim + " --status --out " + out).find("0 running, 1 missing, 0 failed"),
            std::string::npos);
  EXPECT_NE(run(kSim + " --status --out " + out + " --seeds 1-5").find("2 done"),
            std::string::npos);
  EXPECT_NE(run(kSim + " --status --out " + out + " --seeds 1-5").find("3 missing"),
            std::string::npos);
  // Refusals name the option.
  const std::string empty = test::tempPath("outputs_empty");
  fs::create_directories(empty);
  const std::string no_campaign = run(kSim + " --status --out " + empty);
  EXPECT_EQ(no_campaign.substr(0, 2), "2:") << no_campaign;
  EXPECT_NE(no_campaign.find("--status: no campaign in"), std::string::npos) << no_campaign;
  const std::string bad_keep = run(base + " --seeds 1-2 --keep some");
  EXPECT_NE(bad_keep.substr(0, 2), "0:");
  EXPECT_NE(bad_keep.find("--keep"), std::string::npos) << bad_keep;
  const std::string plots = run(base + " --seeds 1-2 --keep outcome --plots");
  EXPECT_EQ(plots.substr(0, 2), "2:") << plots;
  EXPECT_NE(plots.find("--plots needs the trajectory"), std::string::npos) << plots;
  const std::string no_scenario = run(kSim + " --seeds 1-2 --out " + out);
  EXPECT_EQ(no_scenario.substr(0, 2), "2:") << no_scenario;
  EXPECT_NE(no_scenario.find("--scenario is required"), std::string::npos) << no_scenario;
}
