#include "deckland_sim/campaign.h"

#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <vector>

#include "deckland/perception/camera_model.h"
#include "deckland_sim/distortion_map.h"

namespace deckland::sim {
namespace fs = std::filesystem;

std::string seedDir(const std::string& out_dir, std::uint64_t seed) {
  char name[32];
  std::snprintf(name, sizeof name, "seed_%06llu", static_cast<unsigned long long>(seed));
  return out_dir + "/" + name;
}

namespace {

void drawProgress(int done, int total, int landed, int unsafe, int failed, double elapsed_s) {
  const int width = 30;
  const int filled = total > 0 ? done * width / total : width;
  const double eta = done > 0 ? elapsed_s / done * (total - done) : 0;
  std::fprintf(stderr, "\r[%s%s] %d/%d  landed %d  unsafe %d  failed %d  %.0f s left ",
               std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
               total, landed, unsafe, failed, eta);
  std::fflush(stderr);
}

// Percentile by linear interpolation between order statistics (numpy's default).
double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double pos = p / 100.0 * (v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

nlohmann::ordered_json stats(const std::vector<double>& v) {
  nlohmann::ordered_json j;
  j["count"] = v.size();
  if (v.empty()) {
    j["median"] = j["p95"] = j["mean"] = j["max"] = nullptr;
    return j;
  }
  double s = 0;
  for (double x : v) s += x;
  j["median"] = percentile(v, 50);
  j["p95"] = percentile(v, 95);
  j["mean"] = s / v.size();
  j["max"] = *std::max_element(v.begin(), v.end());
  return j;
}

}  // namespace

std::string writeSummary(const std::string& out_dir, std::uint64_t first, std::uint64_t last,
                         const std::string& scenario_path) {
  int runs = 0, landed = 0, unsafe = 0, aborts = 0, missing = 0, failed = 0;
  double sim = 0, wall = 0;
  std::vector<double> err, vz, tilt, ttl;
  std::vector<std::uint64_t> unsafe_seeds, failed_seeds;
  for (std::uint64_t s = first; s <= last; ++s) {
    const std::string f = seedDir(out_dir, s) + "/outcome.json";
    if (!fs::exists(f)) {
      if (fs::exists(seedDir(out_dir, s) + "/error.txt")) {
        ++failed;
        failed_seeds.push_back(s);
      } else {
        ++missing;
      }
      continue;
    }
    nlohmann::json o = nlohmann::json::parse(std::ifstream(f));
    ++runs;
    sim += o["sim_time_s"].get<double>();
    wall += o["wall_time_s"].get<double>();
    aborts += o["aborts"].get<int>();
    if (o["unsafe"].get<bool>()) {
      ++unsafe;
      unsafe_seeds.push_back(s);
    }
    if (o["landed"].get<bool>()) {
      ++landed;
      err.push_back(o["touchdown_error_m"].get<double>());
      vz.push_back(std::abs(o["touchdown_rel_vz_mps"].get<double>()));
      tilt.push_back(o["touchdown_deck_tilt_deg"].get<double>());
      ttl.push_back(o["time_to_land_s"].get<double>());
    }
  }
  nlohmann::ordered_json j;
  j["scenario"] = scenario_path;
  j["seeds"] = {{"first", first}, {"last", last}};
  j["runs"] = runs;
  j["missing"] = missing;
  j["failed"] = failed;
  j["landed"] = landed;
  j["success_rate"] = runs > 0 ? double(landed) / runs : 0.0;
  j["unsafe_count"] = unsafe;
  j["unsafe_seeds"] = unsafe_seeds;
  j["failed_seeds"] = failed_seeds;
  j["aborts"] = aborts;
  j["touchdown_error_m"] = stats(err);
  j["abs_touchdown_rel_vz_mps"] = stats(vz);
  j["touchdown_deck_tilt_deg"] = stats(tilt);
  j["time_to_land_s"] = stats(ttl);
  j["sim_time_s"] = sim;
  j["wall_time_s"] = wall;
  j["real_time_factor"] = wall > 0 ? sim / wall : 0.0;
  const std::string text = j.dump(2) + "\n";
  writeFileAtomic(out_dir + "/summary.json", text);
  return text;
}

CampaignResult runCampaign(const Scenario& base, const PilotFactory& make_pilot,
                           const CampaignOptions& opt) {
  if (opt.jobs < 1) throw std::invalid_argument("jobs must be >= 1");
  if (opt.shard_count < 1 || opt.shard_index < 1 || opt.shard_index > opt.shard_count)
    throw std::invalid_argument("shard must be i/n with 1 <= i <= n");
  fs::create_directories(opt.out_dir);
  CampaignResult res;
  std::vector<std::uint64_t> todo;
  std::uint64_t rank = 0;
  for (std::uint64_t s = opt.first_seed; s <= opt.last_seed; ++s, ++rank) {
    if (static_cast<int>(rank % opt.shard_count) != opt.shard_index - 1) continue;
    if (opt.resume && fs::exists(seedDir(opt.out_dir, s) + "/outcome.json")) {
      ++res.skipped;
      continue;
    }
    todo.push_back(s);
  }
  const int total = static_cast<int>(todo.size());
  if (base.render && total > 0) {
    // The camera's distortion map, made once here: every worker inherits it.
    try {
      distortionMap(loadCameraModel(base.camera));
    } catch (const std::exception&) {
      // A camera file that cannot be read fails each run, with its error.
    }
  }
  int landed = 0, unsafe = 0, done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  std::map<pid_t, std::uint64_t> running;
  std::size_t next = 0;
  std::fflush(stdout);
  std::fflush(stderr);
  if (opt.progress) drawProgress(0, total, 0, 0, 0, 0);
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < opt.jobs) {
      const std::uint64_t seed = todo[next++];
      const std::string dir = seedDir(opt.out_dir, seed);
      fs::remove_all(dir);
      fs::create_directories(dir);
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("fork failed");
      if (pid == 0) {
        int code = 0;
        try {
          Scenario sc = base;
          sc.seed = seed;
          RunOptions ro;
          ro.out_dir = dir;
          ro.plots = opt.plots;
          ro.save_frames = opt.save_frames;
          ro.limits = opt.limits;
          runLanding(sc, make_pilot, ro);
        } catch (const std::exception& e) {
          std::ofstream(dir + "/error.txt") << e.what() << "\n";
          code = 1;
        }
        std::fflush(nullptr);
        _exit(code);
      }
      running[pid] = seed;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::uint64_t seed = it->second;
    running.erase(it);
    ++done;
    const std::string f = seedDir(opt.out_dir, seed) + "/outcome.json";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(f)) {
      ++res.ran;
      const nlohmann::json o = nlohmann::json::parse(std::ifstream(f));
      landed += o["landed"].get<bool>() ? 1 : 0;
      unsafe += o["unsafe"].get<bool>() ? 1 : 0;
    } else {
      ++res.failed;
      if (!fs::exists(seedDir(opt.out_dir, seed) + "/error.txt"))
        std::ofstream(seedDir(opt.out_dir, seed) + "/error.txt")
            << "the run's process died (status " << status << ")\n";
    }
    if (opt.progress)
      drawProgress(done, total, landed, unsafe, res.failed,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  if (opt.progress) std::fprintf(stderr, "\n");
  return res;
}

}  // namespace deckland::sim
