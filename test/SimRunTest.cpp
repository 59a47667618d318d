#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "SimTestUtil.h"
#include "deckland_sim/run.h"
#include "deckland_sim/world.h"

using namespace deckland::sim;
namespace fs = std::filesystem;

namespace {
const std::string& cfg() {
  static const std::string dir = test::makeConfigDir("run");
  return dir;
}
// A short landing near the pad; the vessel's GPS is exact so that the placeholder pilot lands.
std::string shortScenario(bool render) {
  const std::string mission =
      test::writeFile(cfg() + "/short.mission", "takeoff 2.0\nland 0.3 -0.2\n");
  return std::string("time_limit_s: 60\nmission: ") + mission +
         "\nquad: {start: [-3.0, 2.0, 0.0]}\nvessel: {gps_noise_m: 0.0}\nrender: " +
         (render ? "true" : "false") + "\n";
}
nlohmann::json readJson(const std::string& path) {
  return nlohmann::json::parse(std::ifstream(path));
}
std::string tempDir(const std::string& name) {
  const fs::path d = test::tempPath("simrun_" + name);
  fs::remove_all(d);
  return d.string();
}
std::vector<std::map<std::string, std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) head.push_back(c);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::map<std::string, std::string> r;
    std::size_t k = 0;
    for (std::string c; std::getline(ls, c, ',') && k < head.size(); ++k) r[head[k]] = c;
    rows.push_back(r);
  }
  return rows;
}
int checkContracts(const std::string& kind, const std::string& path) {
  const std::string cmd = "/usr/bin/python3 '" DECKLAND_SOURCE_DIR "/tools/check_contracts.py' " +
                          kind + " '" + path + "'";
  return std::system(cmd.c_str());
}
}  // namespace

TEST(SimRunTest, ShortLandingOutcomeAgreesWithTheGroundTruthTrajectory) {
  const Scenario sc = test::scenarioFromText(shortScenario(true), cfg());
  const std::string out = tempDir("short");
  RunOptions ro;
  ro.out_dir = out;
  ro.plots = false;
  const Outcome o = runLanding(sc, scriptedPilotFactory(), ro);
  ASSERT_TRUE(o.landed) << o.end_reason;
  EXPECT_FALSE(o.unsafe);
  EXPECT_GT(o.frames_rendered, 100);
  EXPECT_EQ(o.frames_delivered, o.frames_rendered);  // no faults
  EXPECT_GT(o.ranges_delivered, 100);
  ASSERT_TRUE(fs::exists(out + "/outcome.json"));
  EXPECT_EQ(checkContracts("outcome", out), 0);
  const nlohmann::json j = readJson(out + "/outcome.json");
  EXPECT_TRUE(j["landed"].get<bool>());
  // The touchdown figures agree with the trajectory (ground truth at the control rate).
  const auto rows = readCsv(out + "/trajectory.csv");
  ASSERT_GT(rows.size(), 10u);
  const double t_td = *o.touchdown_time_s;
  const std::map<std::string, std::string>* near = nullptr;
  for (const auto& r : rows)
    if (std::stod(r.at("t_s")) <= t_td) near = &r;
  ASSERT_NE(near, nullptr);
  const double dx = std::stod(near->at("x_m")) - std::stod(near->at("deck_x_m"));
  const double dy = std::stod(near->at("y_m")) - std::stod(near->at("deck_y_m"));
  EXPECT_NEAR(*o.touchdown_error_m, std::hypot(dx, dy), 0.03);
  EXPECT_NEAR(*o.touchdown_rel_vz_mps, std::stod(near->at("vz_mps")), 0.5);
  const double tilt =
      std::hypot(std::stod(near->at("deck_roll_deg")), std::stod(near->at("deck_pitch_deg")));
  EXPECT_NEAR(*o.touchdown_deck_tilt_deg, tilt, 0.3);
  EXPECT_LT(*o.touchdown_deck_tilt_deg, 3.0 * std::sqrt(2.0) + 0.01);
  EXPECT_NEAR(*o.time_to_land_s, t_td - o.landing_start_s, 1e-9);
  // Time in states adds up to the controlled time.
  double sum = 0;
  for (const auto& kv : o.states) sum += kv.second;
  EXPECT_NEAR(sum, o.sim_time_s, 0.1);
  EXPECT_GT(o.states.at("descending"), 0.0);
  // How the run ended, from the ground truth: resting on the deck where it touched down.
  EXPECT_FALSE(o.final_state.empty());
  EXPECT_EQ(j["final_state"].get<std::string>(), o.final_state);
  EXPECT_NEAR(o.final_height_above_deck_m, 0.0, 0.05);
  EXPECT_NEAR(o.final_distance_from_pad_m, *o.touchdown_error_m, 0.05);
  // Camera frames saved on the way down.
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(out)) pngs += e.path().extension() == ".png";
  EXPECT_GE(pngs, 2);
}

TEST(SimRunTest, SameScenarioAndSeedGiveTheSameOutcome) {
  const Scenario sc = test::scenarioFromText(shortScenario(true) + "seed: 5\n", cfg());
  std::string text[2];
  for (int k = 0; k < 2; ++k) {
    RunOptions ro;
    ro.out_dir = tempDir("det" + std::to_string(k));
    ro.plots = false;
    runLanding(sc, scriptedPilotFactory(), ro);
    nlohmann::json j = readJson(ro.out_dir + "/outcome.json");
    j.erase("wall_time_s");
    j.erase("real_time_factor");
    text[k] = j.dump();
    std::ifstream a(ro.out_dir + "/trajectory.csv");
    text[k] += std::string(std::istreambuf_iterator<char>(a), {});
  }
  EXPECT_EQ(text[0], text[1]);
  // Another seed, another sea.
  Scenario other = sc;
  other.seed = 6;
  RunOptions ro;
  ro.out_dir = tempDir("det_other");
  ro.plots = false;
  runLanding(other, scriptedPilotFactory(), ro);
  std::ifstream a(ro.out_dir + "/trajectory.csv");
  EXPECT_EQ(text[0].find(std::string(std::istreambuf_iterator<char>(a), {})), std::string::npos);
}

TEST(SimRunTest, MotorCutHighAboveTheDeckIsUnsafe) {
  // A mission that lands "at" a point over the sea makes the placeholder cut over the sea...
  // instead, cut by hand: a pilot that asks for a motor cut at 2 m.
  struct CutPilot : Pilot {
    deckland::Setpoint step(const SensorFrame& in) override {
      deckland::Setpoint sp;
      sp.position_w = Eigen::Vector3d(0, 0, 2.5);
      sp.motor_cut = in.state.position_w.z() > 2.4 && in.t_s > 5;
      return sp;
    }
    std::string stateName() const override { return "holding"; }
    int aborts() const override { return 0; }
  };
  const Scenario sc = test::scenarioFromText(
      "render: false\ntime_limit_s: 30\nquad: {start: [0.0, 0.0, 1.0]}\n", cfg());
  RunOptions ro;
  ro.out_dir = tempDir("cut");
  ro.plots = false;
  const Outcome o = runLanding(
      sc, [](const PilotContext&) { return std::make_unique<CutPilot>(); }, ro);
  EXPECT_TRUE(o.unsafe);
  EXPECT_FALSE(o.landed);
  EXPECT_TRUE(o.touched_deck);
  EXPECT_GT(std::abs(o.contact_rel_vz_mps), 3.0);
  EXPECT_FALSE(o.touchdown_error_m.has_value());
  EXPECT_EQ(checkContracts("outcome", ro.out_dir), 0);
}

TEST(SimRunTest, TheAutopilotHoldsSetpointsInTheFrameOfItsOwnEstimate) {
  // A GPS-like estimate with a large bias and no white noise; the pilot asks for a fixed point.
  // The autopilot (PX4's stand-in) brings its estimate there, so the true vehicle ends off it by
  // the bias: the estimate and the setpoint agree, the truth and the setpoint do not.
  struct HoldPilot : Pilot {
    deckland::Setpoint sp;
    std::shared_ptr<Eigen::Vector3d> last_est = std::make_shared<Eigen::Vector3d>();
    deckland::Setpoint step(const SensorFrame& in) override {
      *last_est = in.state.position_w;
      sp.stamp_s = in.t_s;
      sp.position_w = Eigen::Vector3d(-6.0, 4.0, 2.5);
      return sp;
    }
    std::string stateName() const override { return "initialization"; }
    int aborts() const override { return 0; }
  };
  const Scenario sc = test::scenarioFromText(
      "time_limit_s: 12\nrender: false\nquad: {start: [-6.0, 4.0, 0.0]}\n"
      "state_estimate: {model: gps, position_noise_m: 0.0, velocity_noise_mps: 0.0, bias_m: 0.5, "
      "bias_tau_s: 1000}\n",
      cfg());
  auto est = std::make_shared<Eigen::Vector3d>();
  Eigen::Vector3d truth_end = Eigen::Vector3d::Zero();
  RunOptions ro;
  ro.on_truth = [&](const WorldTruth& t) { truth_end = t.quad.position_w; };
  runLanding(
      sc,
      [&](const PilotContext&) {
        auto p = std::make_unique<HoldPilot>();
        p->last_est = est;
        return p;
      },
      ro);
  const Eigen::Vector3d sp(-6.0, 4.0, 2.5);
  EXPECT_LT((*est - sp).norm(), 0.1) << "estimate " << est->transpose();
  const Eigen::Vector3d bias = *est - truth_end;
  EXPECT_GT(bias.norm(), 0.1);  // 1-sigma 0.5 m per axis: this seed's bias is not small
  EXPECT_LT(((truth_end + bias) - sp).norm(), 0.1);
}

TEST(SimRunTest, FaultsReachThePilot) {
  struct Counts {
    int images = 0, ranges = 0, occluded_images = 0, max_echo = 0, in_dropout = 0,
        echo_in_dropout = 0;
    double max_age = 0;
  };
  struct CountingPilot : Pilot {
    explicit CountingPilot(std::shared_ptr<Counts> c) : n(std::move(c)) {}
    std::shared_ptr<Counts> n;
    deckland::Setpoint step(const SensorFrame& in) override {
      Counts& c = *n;
      for (const auto& f : in.images) {
        ++c.images;
        if (f.stamp_s >= 2.0 && f.stamp_s < 3.0) ++c.occluded_images;
        c.max_age = std::max(c.max_age, in.t_s - f.stamp_s);
      }
      for (const auto& r : in.ranges) {
        ++c.ranges;
        c.max_echo += r.range_m == r.max_m;
        if (r.stamp_s >= 3.0 && r.stamp_s < 4.0) {
          ++c.in_dropout;
          c.echo_in_dropout += r.range_m != r.max_m;
        }
      }
      deckland::Setpoint sp;
      sp.position_w = in.state.position_w;
      return sp;
    }
    std::string stateName() const override { return "initialization"; }
    int aborts() const override { return 0; }
  };
  const Scenario sc = test::scenarioFromText(
      "time_limit_s: 5\nfaults:\n  camera_drop_prob: 0.5\n  occlusions_s: [[2.0, 3.0]]\n  "
      "latency_s: 0.1\n"
      "  range_dropouts_s: [[3.0, 4.0]]\nrangefinder: {dropout_prob: 0.5}\nquad: {start: [0.0, "
      "0.0, 1.0]}\n",
      cfg());
  auto seen = std::make_shared<Counts>();
  RunOptions ro;  // no output folder: writes nothing
  const Outcome o = runLanding(
      sc, [&](const PilotContext&) { return std::make_unique<CountingPilot>(seen); }, ro);
  EXPECT_EQ(seen->occluded_images, 0);
  EXPECT_GT(seen->images, 0.3 * (o.frames_rendered - 30));
  EXPECT_LT(seen->images, 0.7 * (o.frames_rendered - 30));
  EXPECT_GE(seen->max_age, 0.1 - 1e-9);
  EXPECT_LT(seen->max_age, 0.1 + 1.0 / 30 + 1e-6);
  EXPECT_GT(seen->max_echo, 0.3 * seen->ranges);
  EXPECT_GE(seen->in_dropout, 25);  // 30 Hz for 1 s
  EXPECT_EQ(seen->echo_in_dropout, 0);
  // It never left the hover it started in, well above the deck.
  EXPECT_EQ(o.end_reason, "time_limit");
  EXPECT_EQ(o.final_state, "initialization");
  EXPECT_GT(o.final_height_above_deck_m, 0.2);
}
