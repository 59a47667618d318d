// Accuracy of both pad-centre methods over a seeded sweep of rendered views (docs/perception.md).
// Reports figures, asserts nothing.
//
//   eval_perception [--views N] [--seed S] [--decimation D] [--pad P] [--camera C] [--json FILE]
//
// Views: height 0.3 .. 4 m above the pad, 0 .. 30 deg off nadir, any azimuth and yaw, image centre
// within 0.3 m of the pad centre, noise 0 .. 4 grey levels, blur 0 .. 0.8 px. A view counts
// ("eligible") when at least one tag of at least 25 px (shortest edge of its black square) is
// wholly in the image; the others are reported but not counted.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "deckland/perception/pad_estimator.h"
#include "deckland/perception/tag_detector.h"
#include "perception_views.h"

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double idx = p / 100.0 * (v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(idx));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - lo) * (v[hi] - v[lo]);
}

// Largest shortest-edge, px, among the tags wholly in the image (0: none).
double biggestWholeTagPx(const deckland::PadLayout& pad, const deckland::CameraModel& cam,
                         const Eigen::Isometry3d& cMp) {
  double best = 0.0;
  for (const auto& t : pad.tags) {
    const auto corners = t.cornersInPad();
    Eigen::Vector2d px[4];
    bool inside = true;
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d p = cMp * corners[c];
      if (p.z() <= 0) {
        inside = false;
        break;
      }
      px[c] = cam.project(p);
      inside = inside && px[c].x() >= 0 && px[c].y() >= 0 && px[c].x() <= cam.width_px - 1 &&
               px[c].y() <= cam.height_px - 1;
    }
    if (!inside) continue;
    double edge = 1e9;
    for (int c = 0; c < 4; ++c) edge = std::min(edge, (px[c] - px[(c + 1) % 4]).norm());
    best = std::max(best, edge);
  }
  return best;
}

struct Tally {
  int eligible = 0, found = 0, reliable = 0, flipped_reliable = 0, flipped_any = 0;
  std::vector<double> pos_near, pos_far, ang;              // reliable estimates
  std::vector<double> pos_near_all, pos_far_all, ang_all;  // every found estimate
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"deckland pad-centre accuracy over rendered views, both methods"};
  std::string pad_path = DECKLAND_SOURCE_DIR "/config/pad.yaml";
  std::string cam_path = DECKLAND_SOURCE_DIR "/config/camera.yaml";
  std::string json_path;
  int n = 400;
  unsigned seed = 1;
  double decimation = 2.0;
  app.add_option("--pad", pad_path, "pad layout YAML");
  app.add_option("--camera", cam_path, "camera calibration YAML");
  app.add_option("--views", n, "views in the sweep")->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "seed of the sweep");
  app.add_option("--decimation", decimation, "AprilTag quad_decimate")->check(CLI::Range(1.0, 8.0));
  app.add_option("--json", json_path, "also write the figures as JSON to this file");
  bool list_flipped = false;
  app.add_flag("--list-flipped", list_flipped,
               "print every estimate more than 10 deg off, with its view");
  CLI11_PARSE(app, argc, argv);

  const deckland::PadLayout pad = deckland::loadPadLayout(pad_path);
  const deckland::CameraModel cam = deckland::loadCameraModel(cam_path);
  deckland::DetectorConfig dcfg;
  dcfg.decimation = decimation;
  deckland::TagDetector detector(pad, cam, dcfg);
  const deckland::PadMethod methods[2] = {deckland::PadMethod::kAreaWeighted,
                                          deckland::PadMethod::kJoint};
  std::vector<deckland::PadEstimator> estimators;
  for (auto m : methods) {
    deckland::PadEstimatorConfig c;
    c.method = m;
    estimators.emplace_back(pad, cam, c);
  }
  Tally tally[2];
  int ineligible = 0;
  int view_index = -1;
  for (const auto& v : deckland_bench::sweepViews(n, seed)) {
    ++view_index;
    const Eigen::Isometry3d truth = v.cMp();
    if (biggestWholeTagPx(pad, cam, truth) < 25.0) {
      ++ineligible;
      continue;
    }
    const auto dets = detector.detect(deckland_bench::renderSweepView(pad, cam, v).view());
    const double range = truth.translation().norm();
    for (int k = 0; k < 2; ++k) {
      Tally& t = tally[k];
      ++t.eligible;
      const deckland::PadEstimate e = estimators[k].estimate(dets, 0.0);
      if (!e.found) continue;
      ++t.found;
      const double pos = (e.cMp.translation() - truth.translation()).norm();
      const double ang =
          Eigen::AngleAxisd(e.cMp.linear().transpose() * truth.linear()).angle() * 180.0 / M_PI;
      if (ang > 10.0) ++t.flipped_any;
      if (ang > 10.0 && list_flipped) {
        std::printf(
            "flipped: view %d %s h=%.2f m tilt=%.1f deg range=%.2f m: %.1f deg off, reliable=%d, "
            "tags",
            view_index, deckland::toString(methods[k]).c_str(), v.height_m,
            v.off_nadir_rad * 180 / M_PI, range, ang, int(e.reliable));
        for (const auto& d : dets)
          std::printf(" %d(area %.0f, rms %.2f/%.2f%s)", d.id, d.area_px2, d.reprojection_error_px,
                      d.alt_reprojection_error_px, d.ambiguous ? ", ambiguous" : "");
        std::printf("\n");
      }
      (range <= 2.0 ? t.pos_near_all : t.pos_far_all).push_back(pos);
      t.ang_all.push_back(ang);
      if (!e.reliable) continue;
      ++t.reliable;
      if (ang > 10.0) ++t.flipped_reliable;
      (range <= 2.0 ? t.pos_near : t.pos_far).push_back(pos);
      t.ang.push_back(ang);
    }
  }
  std::printf(
      "deckland perception evaluation: %d views (seed %u), %d eligible (a tag >= 25 px wholly "
      "in view), decimation %.1f\n",
      n, seed, n - ineligible, decimation);
  std::printf("%-46s %14s %14s %s\n", "figure", "area_weighted", "joint", "target");
  auto row = [&](const char* name, double a, double b, const char* target,
                 const char* fmt = "%14.2f") {
    std::printf("%-46s ", name);
    std::printf(fmt, a);
    std::printf(" ");
    std::printf(fmt, b);
    std::printf(" %s\n", target);
  };
  auto pct = [](int a, int b) { return b ? 100.0 * a / b : std::nan(""); };
  row("found, % of eligible views", pct(tally[0].found, tally[0].eligible),
      pct(tally[1].found, tally[1].eligible), ">= 95");
  row("reliable, % of eligible views", pct(tally[0].reliable, tally[0].eligible),
      pct(tally[1].reliable, tally[1].eligible), "");
  row("p95 position error, range <= 2 m, reliable, cm", 100 * percentile(tally[0].pos_near, 95),
      100 * percentile(tally[1].pos_near, 95), "<= 1.0");
  row("p95 position error, 2 < range <= 4 m, rel., cm", 100 * percentile(tally[0].pos_far, 95),
      100 * percentile(tally[1].pos_far, 95), "<= 2.5");
  row("p95 orientation error, reliable, deg", percentile(tally[0].ang, 95),
      percentile(tally[1].ang, 95), "<= 1.0");
  row("p95 position error, range <= 2 m, all found, cm",
      100 * percentile(tally[0].pos_near_all, 95), 100 * percentile(tally[1].pos_near_all, 95), "");
  row("p95 position error, 2 < range <= 4 m, all, cm", 100 * percentile(tally[0].pos_far_all, 95),
      100 * percentile(tally[1].pos_far_all, 95), "");
  row("p95 orientation error, all found, deg", percentile(tally[0].ang_all, 95),
      percentile(tally[1].ang_all, 95), "");
  row("flipped (> 10 deg) among all found", tally[0].flipped_any, tally[1].flipped_any, "",
      "%14.0f");
  row("flipped (> 10 deg) reported reliable", tally[0].flipped_reliable, tally[1].flipped_reliable,
      "0", "%14.0f");
  std::printf(
      "(views with range > 4 m are counted in found and orientation, not in the position bands)\n");

  if (!json_path.empty()) {
    nlohmann::json j;
    j["views"] = n;
    j["seed"] = seed;
    j["eligible"] = n - ineligible;
    for (int k = 0; k < 2; ++k) {
      const Tally& t = tally[k];
      nlohmann::json m;
      m["found_pct"] = pct(t.found, t.eligible);
      m["reliable_pct"] = pct(t.reliable, t.eligible);
      m["p95_position_error_m_range_le_2m"] = percentile(t.pos_near, 95);
      m["p95_position_error_m_range_2_4m"] = percentile(t.pos_far, 95);
      m["p95_orientation_error_deg"] = percentile(t.ang, 95);
      m["flipped_reported_reliable"] = t.flipped_reliable;
      j[deckland::toString(methods[k])] = m;
    }
    std::ofstream(json_path) << j.dump(2) << "\n";
  }
  return 0;
}
