#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "SimTestUtil.h"
#include "deckland_sim/campaign.h"

using namespace deckland::sim;
namespace fs = std::filesystem;

namespace {
const std::string& cfg() {
  static const std::string dir = test::makeConfigDir("campaign");
  return dir;
}
Scenario quickScenario() {
  const std::string mission = test::writeFile(cfg() + "/quick.mission", "takeoff 1.5\nland 0 0\n");
  return test::scenarioFromText(
      "time_limit_s: 40\nrender: false\nmission: " + mission +
          "\nquad: {start: [-3.0, 2.0, 0.0]}\nvessel: {gps_noise_m: 0.05}\n",
      cfg());
}
std::string tempDir(const std::string& name) {
  const fs::path d = test::tempPath("campaign_" + name);
  fs::remove_all(d);
  return d.string();
}
nlohmann::json outcomeOf(const std::string& dir, std::uint64_t seed) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream(seedDir(dir, seed) + "/outcome.json"));
  j.erase("wall_time_s");
  j.erase("real_time_factor");
  return j;
}
int check(const std::string& kind, const std::string& path) {
  const std::string cmd = "/usr/bin/python3 '" DECKLAND_SOURCE_DIR "/tools/check_contracts.py' " +
                          kind + " '" + path + "'";
  return std::system(cmd.c_str());
}
}  // namespace

TEST(CampaignTest, RunsEverySeedAndSummarises) {
  CampaignOptions o;
  o.out_dir = tempDir("all");
  o.first_seed = 3;
  o.last_seed = 6;
  o.jobs = 2;
  const CampaignResult r = runCampaign(quickScenario(), scriptedPilotFactory(), o);
  EXPECT_EQ(r.ran, 4);
  EXPECT_EQ(r.failed, 0);
  const nlohmann::json s = nlohmann::json::parse(writeSummary(o.out_dir, 3, 6, "quick"));
  EXPECT_EQ(s["runs"], 4);
  EXPECT_EQ(s["missing"], 0);
  int landed = 0;
  for (std::uint64_t k = 3; k <= 6; ++k) landed += outcomeOf(o.out_dir, k)["landed"].get<bool>();
  EXPECT_EQ(s["landed"], landed);
  EXPECT_DOUBLE_EQ(s["success_rate"].get<double>(), landed / 4.0);
  EXPECT_GT(s["real_time_factor"].get<double>(), 0.0);
  EXPECT_EQ(check("outcome", o.out_dir), 0);
  EXPECT_EQ(check("summary", o.out_dir + "/summary.json"), 0);
}

TEST(CampaignTest, OutcomesDoNotDependOnJobsOrShards) {
  CampaignOptions a;
  a.out_dir = tempDir("jobs1");
  a.first_seed = 10;
  a.last_seed = 12;
  a.jobs = 1;
  runCampaign(quickScenario(), scriptedPilotFactory(), a);
  CampaignOptions b = a;
  b.out_dir = tempDir("shards");
  b.jobs = 2;
  b.shard_count = 2;
  b.shard_index = 1;
  EXPECT_EQ(runCampaign(quickScenario(), scriptedPilotFactory(), b).ran, 2);  // seeds 10, 12
  EXPECT_FALSE(fs::exists(seedDir(b.out_dir, 11) + "/outcome.json"));
  b.shard_index = 2;
  EXPECT_EQ(runCampaign(quickScenario(), scriptedPilotFactory(), b).ran, 1);  // seed 11
  for (std::uint64_t k = 10; k <= 12; ++k)
    EXPECT_EQ(outcomeOf(a.out_dir, k), outcomeOf(b.out_dir, k)) << k;
  EXPECT_NE(outcomeOf(a.out_dir, 10)["sim_time_s"], nlohmann::json());
}

TEST(CampaignTest, ResumeFinishesAnInterruptedCampaign) {
  CampaignOptions o;
  o.out_dir = tempDir("resume");
  o.first_seed = 1;
  o.last_seed = 4;
  o.jobs = 2;
  runCampaign(quickScenario(), scriptedPilotFactory(), o);
  const nlohmann::json kept = outcomeOf(o.out_dir, 1);
  // "Interrupt": seed 3 never finished (no outcome.json), seed 4 left a half-written folder.
  fs::remove(seedDir(o.out_dir, 3) + "/outcome.json");
  fs::remove(seedDir(o.out_dir, 4) + "/outcome.json");
  const nlohmann::json s0 = nlohmann::json::parse(writeSummary(o.out_dir, 1, 4, "quick"));
  EXPECT_EQ(s0["missing"], 2);
  o.resume = true;
  const CampaignResult r = runCampaign(quickScenario(), scriptedPilotFactory(), o);
  EXPECT_EQ(r.skipped, 2);
  EXPECT_EQ(r.ran, 2);
  EXPECT_EQ(outcomeOf(o.out_dir, 1), kept);
  const nlohmann::json s = nlohmann::json::parse(writeSummary(o.out_dir, 1, 4, "quick"));
  EXPECT_EQ(s["runs"], 4);
  EXPECT_EQ(s["missing"], 0);
}

TEST(CampaignTest, TheCommandRunsALandingAndACampaign) {
  const std::string exe = std::string(DECKLAND_TOOLS_DIR) + "/deckland_sim";
  const std::string scen =
      test::writeFile(cfg() + "/scenarios/cmd.yaml",
                      "time_limit_s: 40\nrender: false\nmission: ../quick.mission\n"
                      "quad: {start: [-3.0, 2.0, 0.0]}\n");
  quickScenario();  // writes quick.mission
  const std::string one = tempDir("cmd_one"), many = tempDir("cmd_many");
  ASSERT_EQ(std::system(
                (exe + " --scenario " + scen + " --seed 2 --no-plots --out " + one + " > /dev/null")
                    .c_str()),
            0);
  EXPECT_EQ(check("outcome", one), 0);
  ASSERT_EQ(std::system((exe + " --scenario " + scen + " --seeds 1-3 --jobs 2 --out " + many +
                         " > /dev/null")
                            .c_str()),
            0);
  EXPECT_EQ(check("outcome", many), 0);
  EXPECT_EQ(check("summary", many + "/summary.json"), 0);
  // The single run and the campaign's run of seed 2 agree.
  nlohmann::json a = nlohmann::json::parse(std::ifstream(one + "/outcome.json"));
  a.erase("wall_time_s");
  a.erase("real_time_factor");
  EXPECT_EQ(a, outcomeOf(many, 2));
  // A bad scenario is refused with its key.
  const std::string bad = test::writeFile(cfg() + "/scenarios/bad.yaml", "sea: {heave: 1}\n");
  EXPECT_NE(std::system(
                (exe + " --scenario " + bad + " --out " + one + " 2> " + one + "/err.txt").c_str()),
            0);
  std::ifstream err(one + "/err.txt");
  const std::string msg((std::istreambuf_iterator<char>(err)), {});
  EXPECT_NE(msg.find("sea.heave"), std::string::npos) << msg;
}
