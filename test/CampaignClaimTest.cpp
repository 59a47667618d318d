// Claims on a campaign's seeds (claim.h): a seed held by another live campaign is taken, not run
// and not failed; a stale claim (its process gone on this host, or not refreshed for the timeout)
// is taken over; the summary counts a held seed as running.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <ctime>
#include <filesystem>
#include <fstream>

#include "SimTestUtil.h"
#include "deckland_sim/campaign.h"
#include "deckland_sim/campaign_files.h"
#include "deckland_sim/claim.h"

using namespace deckland::sim;
namespace fs = std::filesystem;

namespace {
const std::string& cfg() {
  static const std::string dir = test::makeConfigDir("claim");
  return dir;
}
Scenario quickScenario() {
  const std::string mission = test::writeFile(cfg() + "/quick.mission", "takeoff 1.5\nland 0 0\n");
  return test::scenarioFromText(
      "time_limit_s: 20\nrender: false\nmission: " + mission +
          "\nquad: {start: [-3.0, 2.0, 0.0]}\nvessel: {gps_noise_m: 0.05}\n",
      cfg());
}
CampaignOptions options(const std::string& name) {
  CampaignOptions o;
  o.out_dir = test::tempPath("claim_" + name);
  fs::remove_all(o.out_dir);
  o.first_seed = 1;
  o.last_seed = 3;
  o.jobs = 2;
  return o;
}
// A claim on seed 2 as another campaign would leave it, its modification time age_s ago.
void claimAs(const CampaignOptions& o, const std::string& text, double age_s) {
  const std::string dir = seedDir(o.out_dir, 2);
  test::writeFile(dir + "/claim", text);
  const timespec t{std::time(nullptr) - static_cast<std::time_t>(age_s), 0};
  const timespec times[2] = {t, t};
  ASSERT_EQ(utimensat(AT_FDCWD, (dir + "/claim").c_str(), times, 0), 0);
}
// The id of a process that has ended.
pid_t goneProcess() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  waitpid(pid, nullptr, 0);
  return pid;
}
}  // namespace

TEST(CampaignClaimTest, ASeedHeldByALiveCampaignIsTakenNotRunNorFailed) {
  CampaignOptions o = options("live");
  claimAs(o, hostName() + " " + std::to_string(getppid()) + " 0\n", 0);
  const CampaignResult r = runCampaign(quickScenario(), scriptedPilotFactory(), o);
  EXPECT_EQ(r.ran, 2);
  EXPECT_EQ(r.taken, 1);
  EXPECT_EQ(r.failed, 0);
  EXPECT_FALSE(fs::exists(seedDir(o.out_dir, 2) + "/outcome.json"));
  EXPECT_TRUE(fs::exists(seedDir(o.out_dir, 2) + "/claim"));   // the holder's, left alone
  EXPECT_FALSE(fs::exists(seedDir(o.out_dir, 1) + "/claim"));  // this campaign's, released
  const nlohmann::json s = nlohmann::json::parse(writeSummary(o.out_dir, 1, 3, "quick"));
  EXPECT_EQ(s["runs"], 2);
  EXPECT_EQ(s["running"], 1);
  EXPECT_EQ(s["failed"], 0);
  EXPECT_EQ(s["missing"], 0);
  const SeedStates st = seedStates(o.out_dir, 1, 3);
  EXPECT_EQ(st.done, 2);
  EXPECT_EQ(st.running, 1);
}

TEST(CampaignClaimTest, AClaimWhoseProcessIsGoneIsTakenOver) {
  CampaignOptions o = options("gone");
  claimAs(o, hostName() + " " + std::to_string(goneProcess()) + " 0\n", 0);
  const CampaignResult r = runCampaign(quickScenario(), scriptedPilotFactory(), o);
  EXPECT_EQ(r.ran, 3);
  EXPECT_EQ(r.taken, 0);
  EXPECT_TRUE(fs::exists(seedDir(o.out_dir, 2) + "/outcome.json"));
  EXPECT_FALSE(fs::exists(seedDir(o.out_dir, 2) + "/claim"));
}

TEST(CampaignClaimTest, AClaimOfAnotherHostIsTakenOverOnlyAfterTheTimeout) {
  CampaignOptions o = options("timeout");
  o.claim_timeout_s = 600;
  claimAs(o, "another-host-of-the-cluster 12345 0\n", 10);
  CampaignResult r = runCampaign(quickScenario(), scriptedPilotFactory(), o);
  EXPECT_EQ(r.taken, 1);
  EXPECT_EQ(r.ran, 2);
  claimAs(o, "another-host-of-the-cluster 12345 0\n", 1000);
  o.resume = true;
  r = runCampaign(quickScenario(), scriptedPilotFactory(), o);
  EXPECT_EQ(r.skipped, 2);
  EXPECT_EQ(r.ran, 1);
  EXPECT_EQ(r.taken, 0);
  EXPECT_TRUE(fs::exists(seedDir(o.out_dir, 2) + "/outcome.json"));
}

TEST(CampaignClaimTest, ASeedCompletedByAnotherCampaignMeanwhileIsTaken) {
  CampaignOptions o = options("meanwhile");
  o.jobs = 1;
  // Seed 3's outcome appears while seed 1 runs (as another campaign would write it).
  const Scenario sc = quickScenario();
  const PilotFactory pilot = [&](const PilotContext& ctx) {
    fs::create_directories(seedDir(o.out_dir, 3));
    std::ofstream(seedDir(o.out_dir, 3) + "/outcome.json") << "{\"landed\": true}\n";
    return scriptedPilotFactory()(ctx);
  };
  // The pilot runs in the forked worker: its write reaches the folder before seed 3 is claimed.
  const CampaignResult r = runCampaign(sc, pilot, o);
  EXPECT_EQ(r.ran, 2);
  EXPECT_EQ(r.taken, 1);
  EXPECT_EQ(r.failed, 0);
}
