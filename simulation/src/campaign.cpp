#include "deckland_sim/campaign.h"

#include "deckland_sim/claim.h"

#include <nlohmann/json.hpp>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <vector>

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
                         const std::string& scenario_path, double claim_timeout_s) {
  int runs = 0, landed = 0, unsafe = 0, aborts = 0, missing = 0, failed = 0, running = 0;
  double sim = 0, wall = 0;
  std::vector<double> err, vz, tilt, ttl;
  std::vector<std::uint64_t> unsafe_seeds, failed_seeds;
  for (std::uint64_t s = first; s <= last; ++s) {
    const std::string f = seedDir(out_dir, s) + "/outcome.json";
    if (!fs::exists(f)) {
      if (claimIsLive(seedDir(out_dir, s), claim_timeout_s)) {
        ++running;
      } else if (fs::exists(seedDir(out_dir, s) + "/error.txt")) {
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
  j["running"] = running;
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

namespace {

// The signal that stops the campaign (SIGTERM or SIGINT), and how many came.
volatile std::sig_atomic_t g_stop_signal = 0;
volatile std::sig_atomic_t g_stop_count = 0;
void onStopSignal(int sig) {
  g_stop_signal = sig;
  g_stop_count = g_stop_count + 1;
}

// A worker's grace: at the first SIGTERM or SIGINT its run has this long to finish (SIGALRM, whose
// default action ends the process, then stops it: the campaign discards the run).
volatile std::sig_atomic_t g_worker_grace_s = 0;
volatile std::sig_atomic_t g_worker_stopping = 0;
void onWorkerStopSignal(int) {
  if (g_worker_stopping) return;
  g_worker_stopping = 1;
  alarm(static_cast<unsigned>(g_worker_grace_s));
}

// SIGTERM and SIGINT caught by the campaign while it runs; restored when it returns.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    g_stop_count = 0;
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: a wait is interrupted
    sigaction(SIGTERM, &sa, &old_term_);
    sigaction(SIGINT, &sa, &old_int_);
  }
  ~StopSignals() {
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGINT, &old_int_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_term_ {
  }, old_int_{};
};

// In the forked worker: its own process group (the campaign forwards signals to it), ended with
// the campaign if that dies, and the grace handler on SIGTERM and SIGINT.
void becomeWorker(pid_t campaign_pid, int grace_s) {
  setpgid(0, 0);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != campaign_pid) _exit(1);
  g_worker_grace_s = grace_s;
  g_worker_stopping = 0;
  struct sigaction sa {};
  sa.sa_handler = grace_s > 0 ? onWorkerStopSignal : SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  signal(SIGALRM, SIG_DFL);
}

void sleepBriefly() {
  const timespec ts{0, 50'000'000};  // 50 ms
  nanosleep(&ts, nullptr);
}

bool outcomeFromBefore(const std::string& dir, std::filesystem::file_time_type since) {
  std::error_code ec;
  const auto t = fs::last_write_time(dir + "/outcome.json", ec);
  return !ec && t >= since;
}

}  // namespace

CampaignResult runCampaign(const Scenario& base, const PilotFactory& make_pilot,
                           const CampaignOptions& opt) {
  if (opt.jobs < 1) throw std::invalid_argument("jobs must be >= 1");
  if (opt.shard_count < 1 || opt.shard_index < 1 || opt.shard_index > opt.shard_count)
    throw std::invalid_argument("shard must be i/n with 1 <= i <= n");
  if (opt.grace_s < 0) throw std::invalid_argument("grace must be >= 0 s");
  if (!(opt.claim_timeout_s > 0)) throw std::invalid_argument("claim timeout must be > 0 s");
  fs::create_directories(opt.out_dir);
  // An outcome written after this instant came from another campaign running beside this one.
  const auto started = fs::file_time_type::clock::now();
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
  // The camera's distortion map and the tag family's decoding table, made once here: every worker
  // inherits them.
  if (total > 0) prepareSharedTables(base);
  int landed = 0, unsafe = 0, done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_refresh = t0;
  const double refresh_s = std::max(1.0, opt.claim_timeout_s / 4);
  std::map<pid_t, std::uint64_t> running;
  std::size_t next = 0;
  std::fflush(stdout);
  std::fflush(stderr);
  const StopSignals stop_signals;
  const pid_t self = getpid();
  bool stopping = false, killed = false;
  std::chrono::steady_clock::time_point kill_at{};
  const auto progress = [&] {
    if (opt.progress)
      drawProgress(done, total, landed, unsafe, res.failed,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  };
  const auto signalWorkers = [&](int sig) {
    for (const auto& r : running) kill(-r.first, sig);
  };
  if (opt.progress) drawProgress(0, total, 0, 0, 0, 0);
  while ((!stopping && next < todo.size()) || !running.empty()) {
    if (g_stop_signal != 0 && !stopping) {
      stopping = true;
      res.stop_signal = g_stop_signal;
      signalWorkers(g_stop_signal);
      kill_at = std::chrono::steady_clock::now() + std::chrono::seconds(opt.grace_s + 2);
    }
    if (stopping && !killed && (g_stop_count > 1 || std::chrono::steady_clock::now() >= kill_at)) {
      signalWorkers(SIGKILL);
      killed = true;
    }
    while (!stopping && next < todo.size() && static_cast<int>(running.size()) < opt.jobs) {
      const std::uint64_t seed = todo[next++];
      const std::string dir = seedDir(opt.out_dir, seed);
      if ((!opt.resume && outcomeFromBefore(dir, started) && !fs::exists(dir + "/claim")) ||
          claimSeed(dir, opt.claim_timeout_s) == ClaimResult::taken) {
        ++res.taken;
        ++done;
        progress();
        continue;
      }
      if (opt.resume && fs::exists(dir + "/outcome.json")) {  // finished since the listing
        releaseClaim(dir);
        ++res.taken;
        ++done;
        progress();
        continue;
      }
      for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename() != "claim") fs::remove_all(e.path());
      sigset_t block, old;
      sigemptyset(&block);
      sigaddset(&block, SIGTERM);
      sigaddset(&block, SIGINT);
      sigprocmask(SIG_BLOCK, &block, &old);
      const pid_t pid = fork();
      if (pid < 0) {
        sigprocmask(SIG_SETMASK, &old, nullptr);
        releaseClaim(dir);
        throw std::runtime_error("fork failed");
      }
      if (pid == 0) {
        becomeWorker(self, opt.grace_s);
        sigprocmask(SIG_SETMASK, &old, nullptr);
        int code = 0;
        try {
          Scenario sc = base;
          sc.seed = seed;
          RunOptions ro;
          ro.out_dir = dir;
          ro.plots = opt.plots;
          ro.save_frames = opt.save_frames;
          ro.keep = opt.keep;
          ro.limits = opt.limits;
          runLanding(sc, make_pilot, ro);
        } catch (const std::exception& e) {
          std::ofstream(dir + "/error.txt") << e.what() << "\n";
          code = 1;
        }
        std::fflush(nullptr);
        _exit(code);
      }
      setpgid(pid, pid);
      sigprocmask(SIG_SETMASK, &old, nullptr);
      running[pid] = seed;
    }
    if (running.empty()) continue;
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t pid = waitpid(it->first, &status, WNOHANG);
      if (pid == 0 || (pid < 0 && errno == EINTR)) {
        ++it;
        continue;
      }
      reaped = true;
      const std::uint64_t seed = it->second;
      kill(-it->first, SIGKILL);  // anything the run started and left behind
      it = running.erase(it);
      ++done;
      const std::string dir = seedDir(opt.out_dir, seed);
      const std::string f = dir + "/outcome.json";
      const bool ended_by_signal = pid > 0 && WIFSIGNALED(status);
      if (pid > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(f)) {
        ++res.ran;
        const nlohmann::json o = nlohmann::json::parse(std::ifstream(f));
        landed += o["landed"].get<bool>() ? 1 : 0;
        unsafe += o["unsafe"].get<bool>() ? 1 : 0;
        releaseClaim(dir);
      } else if (stopping && (ended_by_signal || !fs::exists(dir + "/error.txt"))) {
        ++res.discarded;  // stopped by the signal: nothing of it is kept
        fs::remove_all(dir);
      } else {
        ++res.failed;
        if (!fs::exists(dir + "/error.txt"))
          std::ofstream(dir + "/error.txt") << "the run's process died (status " << status << ")\n";
        releaseClaim(dir);
      }
      progress();
    }
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_refresh).count() >= refresh_s) {
      for (const auto& r : running) refreshClaim(seedDir(opt.out_dir, r.second));
      last_refresh = now;
    }
    if (!reaped) sleepBriefly();
  }
  if (!stopping && g_stop_signal != 0) res.stop_signal = g_stop_signal;
  res.not_started = static_cast<int>(todo.size() - next);
  if (opt.progress) std::fprintf(stderr, "\n");
  return res;
}

}  // namespace deckland::sim
