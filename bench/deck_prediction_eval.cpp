// Deck-motion prediction against ground truth, by horizon and sea state, in simulated landings
// flown by the library's pilot (deckland::LandingPipeline through LibraryPilot, fed only the
// simulated sensors). At every control step the pilot's DeckPredictor (read through
// LandingPipeline::deckPredictor()) is asked for the deck's heave, roll and pitch 0.5, 1, 2 and
// 3 s ahead; the truth comes from RunOptions::on_truth (never given to the pilot). Printed per
// scenario, axis and horizon: the RMS prediction error, its ratio to the RMS of the deck motion
// itself (about its mean: the error of predicting the mean) and to a hold-last-value baseline
// (the TRUE value now held for h seconds: a baseline without noise or latency), and the share of
// predictions the predictor was confident in, with the RMS over those. It asserts nothing.
//
//   deckland_deck_prediction_eval --scenario config/scenarios/paper.yaml [--scenario ...]
//       [--seeds 1-10] [--landing-config FILE]
#include <CLI/CLI.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "deckland/estimation/deck_predictor.h"
#include "deckland/estimation/pad_in_world.h"
#include "deckland_sim/library_pilot.h"
#include "deckland_sim/run.h"
#include "deckland_sim/scenario.h"
#include "deckland_sim/world.h"

namespace {

constexpr std::array<double, 4> kHorizons{0.5, 1.0, 2.0, 3.0};
constexpr std::array<deckland::DeckAxis, 3> kAxes{
    deckland::DeckAxis::kHeave, deckland::DeckAxis::kRoll, deckland::DeckAxis::kPitch};

struct TruthSample {
  double t, v[3];
};
struct Pred {
  double target_t, now_t;
  int axis, h;
  double value;
  bool confident;
};

struct Acc {
  double sq = 0, sq_hold = 0, n = 0, sq_conf = 0, n_conf = 0;
};

// Truth at t by linear interpolation in the control-rate samples (nullptr outside).
bool truthAt(const std::vector<TruthSample>& s, double t, double out[3]) {
  if (s.empty() || t < s.front().t || t > s.back().t) return false;
  std::size_t lo = 0, hi = s.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (s[mid].t <= t ? lo : hi) = mid;
  }
  const double span = s[hi].t - s[lo].t;
  const double u = span > 0 ? (t - s[lo].t) / span : 0.0;
  for (int k = 0; k < 3; ++k) out[k] = (1 - u) * s[lo].v[k] + u * s[hi].v[k];
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"deck-motion prediction error against ground truth in simulated landings"};
  std::vector<std::string> scenarios;
  std::string seeds = "1-10", landing_config, observations_csv;
  app.add_option("--scenario", scenarios, "scenario files")->required();
  app.add_option("--seeds", seeds, "seed range A-B");
  app.add_option("--landing-config", landing_config, "landing.yaml for the pilot");
  app.add_option(
      "--observations", observations_csv,
      "write every pad observation (the deck roll, pitch and height the predictor is fed) "
      "beside the truth at its stamp to this CSV");
  CLI11_PARSE(app, argc, argv);
  const auto dash = seeds.find('-');
  const unsigned long s0 = std::stoul(seeds.substr(0, dash));
  const unsigned long s1 = dash == std::string::npos ? s0 : std::stoul(seeds.substr(dash + 1));

  std::FILE* obs_out = nullptr;
  if (!observations_csv.empty()) {
    obs_out = std::fopen(observations_csv.c_str(), "w");
    if (!obs_out) {
      std::fprintf(stderr, "--observations: cannot write %s\n", observations_csv.c_str());
      return 2;
    }
    std::fprintf(obs_out,
                 "scenario,seed,stamp_s,roll_deg,pitch_deg,pad_z_m,true_roll_deg,true_pitch_deg,"
                 "true_deck_z_m,quad_roll_deg,quad_pitch_deg,tags_used,quad_height_m\n");
  }
  std::printf(
      "| scenario | axis | horizon | predictions | RMS error | / RMS of the motion | / "
      "hold-last-value | confident | RMS when confident |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : scenarios) {
    std::array<std::array<Acc, kHorizons.size()>, 3> acc{};
    double motion_sq[3] = {0, 0, 0}, motion_sum[3] = {0, 0, 0}, motion_n = 0;
    int landed = 0;
    for (unsigned long seed = s0; seed <= s1; ++seed) {
      deckland::sim::Scenario sc = deckland::sim::loadScenario(path);
      sc.seed = seed;
      deckland::sim::LibraryPilot* pilot = nullptr;
      const deckland::sim::PilotFactory base = deckland::sim::libraryPilotFactory(landing_config);
      const deckland::sim::PilotFactory factory = [&](const deckland::sim::PilotContext& ctx) {
        auto p = base(ctx);
        pilot = static_cast<deckland::sim::LibraryPilot*>(p.get());
        return p;
      };
      std::vector<TruthSample> truth;
      std::vector<Pred> preds;
      std::vector<deckland::PadObservation> observations;
      std::vector<Eigen::Vector2d> quad_rp;  // the true vehicle roll, pitch at each truth sample
      std::vector<double> quad_height;       // the true body height above the deck's origin, m
      deckland::sim::RunOptions opt;
      opt.plots = false;
      opt.write_trajectory = false;
      opt.save_frames = 0;
      opt.on_truth = [&](const deckland::sim::WorldTruth& w) {
        // The pilot's predictions made at its previous step (its state is that of the last step).
        if (pilot) {
          const deckland::PadObservation& o = pilot->pipeline().lastObservation();
          if (obs_out && o.valid &&
              (observations.empty() || o.stamp_s > observations.back().stamp_s))
            observations.push_back(o);
          const deckland::DeckPredictor& dp = pilot->pipeline().deckPredictor();
          const double now = truth.empty() ? w.t_s : truth.back().t;
          for (int a = 0; a < 3; ++a) {
            for (std::size_t h = 0; h < kHorizons.size(); ++h) {
              const deckland::DeckPrediction d = dp.predict(kAxes[a], now + kHorizons[h]);
              if (!d.valid) continue;
              preds.push_back({now + kHorizons[h], now, a, static_cast<int>(h), d.value,
                               dp.confident(kAxes[a], std::max(d.horizon_s, 0.5))});
            }
          }
        }
        const Eigen::Vector3d ypr = deckland::yawPitchRoll(w.deck.wMd.linear());
        truth.push_back({w.t_s, {w.deck.wMd.translation().z(), ypr[2], ypr[1]}});
        const Eigen::Vector3d qypr = deckland::yawPitchRoll(w.quad.q_wb.toRotationMatrix());
        quad_rp.push_back({qypr[2], qypr[1]});
        quad_height.push_back(w.quad.position_w.z() - w.deck.wMd.translation().z());
      };
      const deckland::sim::Outcome o = deckland::sim::runLanding(sc, factory, opt);
      landed += o.landed;
      for (const deckland::PadObservation& ob : observations) {
        double at[3];
        if (!truthAt(truth, ob.stamp_s, at)) continue;
        std::size_t k = 0;
        while (k + 1 < truth.size() && truth[k + 1].t <= ob.stamp_s) ++k;
        constexpr double kDeg = 180.0 / M_PI;
        std::fprintf(obs_out, "%s,%lu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%zu,%.4f\n",
                     path.c_str(), seed, ob.stamp_s, ob.deck_roll_rad * kDeg,
                     ob.deck_pitch_rad * kDeg, ob.position_w.z(), at[1] * kDeg, at[2] * kDeg, at[0],
                     quad_rp[k][0] * kDeg, quad_rp[k][1] * kDeg, ob.tags_used.size(),
                     quad_height[k]);
      }
      for (const Pred& p : preds) {
        double at_target[3], at_now[3];
        if (!truthAt(truth, p.target_t, at_target) || !truthAt(truth, p.now_t, at_now)) continue;
        Acc& a = acc[p.axis][p.h];
        const double e = p.value - at_target[p.axis];
        const double e_hold = at_now[p.axis] - at_target[p.axis];
        a.sq += e * e;
        a.sq_hold += e_hold * e_hold;
        a.n += 1;
        if (p.confident) {
          a.sq_conf += e * e;
          a.n_conf += 1;
        }
        if (p.axis == 0 && p.h == 0) {  // the motion itself over the same instants
          for (int k = 0; k < 3; ++k) {
            motion_sum[k] += at_target[k];
            motion_sq[k] += at_target[k] * at_target[k];
          }
          motion_n += 1;
        }
      }
      std::fprintf(stderr, "%s seed %lu: landed %d, %zu predictions\n", path.c_str(), seed,
                   o.landed ? 1 : 0, preds.size());
    }
    const std::string name = path.substr(path.find_last_of('/') + 1);
    for (int a = 0; a < 3; ++a) {
      const double mean = motion_sum[a] / std::max(1.0, motion_n);
      const double motion_rms =
          std::sqrt(std::max(0.0, motion_sq[a] / std::max(1.0, motion_n) - mean * mean));
      const bool angle = a > 0;
      const double unit = angle ? 180.0 / M_PI : 100.0;  // deg or cm
      for (std::size_t h = 0; h < kHorizons.size(); ++h) {
        const Acc& x = acc[a][h];
        const double rms = std::sqrt(x.sq / std::max(1.0, x.n));
        const double hold = std::sqrt(x.sq_hold / std::max(1.0, x.n));
        const double conf = std::sqrt(x.sq_conf / std::max(1.0, x.n_conf));
        std::printf("| %s | %s | %.1f s | %.0f | %.2f %s | %.2f | %.2f | %.0f %% | %.2f %s |\n",
                    name.c_str(), deckland::toString(kAxes[a]).c_str(), kHorizons[h], x.n,
                    rms * unit, angle ? "deg" : "cm", rms / motion_rms, rms / hold,
                    100.0 * x.n_conf / std::max(1.0, x.n), conf * unit, angle ? "deg" : "cm");
      }
      std::printf("| %s | %s | (RMS of the motion) | | %.2f %s | | | | |\n", name.c_str(),
                  deckland::toString(kAxes[a]).c_str(), motion_rms * unit, angle ? "deg" : "cm");
    }
    std::fprintf(stderr, "%s: %d of %lu landed\n", path.c_str(), landed, s1 - s0 + 1);
    std::fflush(stdout);
  }
  if (obs_out) std::fclose(obs_out);
  return 0;
}
