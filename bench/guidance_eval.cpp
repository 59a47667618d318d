// Evaluation of guidance, the state machine and the range filter on the idealised closed loop of
// test/ClosedLoopWorld.h (point-mass vehicle, heaving deck), over many seeds: success rate,
// aborts, touchdown error and relative speed percentiles per sea state and law. It asserts
// nothing; docs/guidance.md quotes what it prints.
//
//   deckland_guidance_eval [--seeds N] [--config landing.yaml] [--mission land.mission]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "ClosedLoopWorld.h"
#include "deckland/input_error.h"

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - i) * (v[j] - v[i]);
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 100;
  std::string config = DECKLAND_SOURCE_DIR "/config/landing.yaml";
  std::string mission = DECKLAND_SOURCE_DIR "/config/land.mission";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) {
      seeds = std::atoi(argv[++i]);
    } else if (a == "--config" && i + 1 < argc) {
      config = argv[++i];
    } else if (a == "--mission" && i + 1 < argc) {
      mission = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--seeds N] [--config landing.yaml] [--mission FILE]\n",
                   argv[0]);
      return 2;
    }
  }
  if (seeds < 1) {
    std::fprintf(stderr, "--seeds: expected a positive count\n");
    return 2;
  }
  deckland::LandingConfig base;
  try {
    base = deckland::loadLandingConfig(config);
    deckland::loadMission(mission);
  } catch (const deckland::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }

  struct Config {
    const char* name;
    double omega, tilt_deg, speed;
    deckland::HorizontalLaw law;
    double tau = 0.5;
  };
  const Config configs[] = {
      {"PI   w0.4  3deg  still", 0.4, 3, 0.0, deckland::HorizontalLaw::kPi},
      {"PI   w0.85 3deg  still", 0.85, 3, 0.0, deckland::HorizontalLaw::kPi},
      {"PI   w1.3  3deg  still", 1.3, 3, 0.0, deckland::HorizontalLaw::kPi},
      {"PI   w1.3  6deg  still", 1.3, 6, 0.0, deckland::HorizontalLaw::kPi},
      {"PI   w0.85 3deg  0.5m/s", 0.85, 3, 0.5, deckland::HorizontalLaw::kPi},
      {"PI   w0.85 3deg  still tau0.25", 0.85, 3, 0.0, deckland::HorizontalLaw::kPi, 0.25},
      {"PI   w1.3  3deg  still tau1.0", 1.3, 3, 0.0, deckland::HorizontalLaw::kPi, 1.0},
      {"PI   w0.85 3deg  0.5m/s tau1.0", 0.85, 3, 0.5, deckland::HorizontalLaw::kPi, 1.0},
      {"PBVS w0.85 3deg  still", 0.85, 3, 0.0, deckland::HorizontalLaw::kPbvs},
      {"PBVS w1.3  3deg  still", 1.3, 3, 0.0, deckland::HorizontalLaw::kPbvs},
      {"PBVS w0.85 3deg  0.5m/s", 0.85, 3, 0.5, deckland::HorizontalLaw::kPbvs},
  };
  std::printf("idealised closed loop, %d seeds each (seeds 1..%d), mission %s\n\n", seeds, seeds,
              mission.c_str());
  std::printf(
      "| case | landed | unsafe | aborts/run | err p50 | err p95 | err max | |vz| p50 | "
      "|vz| p95 | |vz| max | time p50 | min clearance |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Config& c : configs) {
    deckland::LandingConfig cfg = base;
    cfg.landing.horizontal_law = c.law;
    deckland_test::Sea sea;
    sea.omega_radps = c.omega;
    sea.tilt_amp_rad = c.tilt_deg * M_PI / 180;
    sea.vessel_speed_mps = c.speed;
    sea.vehicle_tau_s = c.tau;
    std::vector<double> err, vz, tl;
    int landed = 0, unsafe = 0, aborts = 0;
    double min_clear = 1e9;
    for (int s = 1; s <= seeds; ++s) {
      const auto o = deckland_test::fly(mission, Eigen::Vector3d(-6, 4, 0), sea,
                                        Eigen::Vector2d(0, 0), static_cast<unsigned>(s), cfg);
      aborts += o.aborts;
      min_clear = std::min(min_clear, o.min_height_before_cut_m);
      if (!o.landed) continue;
      ++landed;
      // Unsafe: over the pad's edge zone or faster than the limit, or the deck touched before.
      if (o.touchdown_error_m > 0.35 || std::abs(o.touchdown_rel_vz_mps) > 1.0 ||
          o.min_height_before_cut_m <= 0.0) {
        ++unsafe;
      }
      err.push_back(o.touchdown_error_m);
      vz.push_back(std::abs(o.touchdown_rel_vz_mps));
      tl.push_back(o.time_s);
    }
    std::printf(
        "| %s | %d/%d | %d | %.2f | %.3f m | %.3f m | %.3f m | %.2f m/s | %.2f m/s | "
        "%.2f m/s | %.1f s | %.3f m |\n",
        c.name, landed, seeds, unsafe, static_cast<double>(aborts) / seeds, percentile(err, 0.5),
        percentile(err, 0.95), percentile(err, 1.0), percentile(vz, 0.5), percentile(vz, 0.95),
        percentile(vz, 1.0), percentile(tl, 0.5), min_clear);
  }
  return 0;
}
