// Accuracy of both pad-centre methods over a seeded sweep of rendered views (docs/perception.md).
// Reports figures, asserts nothing.
//
//   eval_perception [--views N] [--seed S] [--decimation D] [--pad P] [--camera C] [--json FILE]
//                   [--sequences] [--perception perception.yaml]
//
// Views: height 0.3 .. 4 m above the pad, 0 .. 30 deg off nadir, any azimuth and yaw, image centre
// within 0.3 m of the pad centre, noise 0 .. 4 grey levels, blur 0 .. 0.8 px. A view counts
// ("eligible") when at least one tag of at least 25 px (shortest edge of its black square) is
// wholly in the image; the others are reported but not counted.
//
// --sequences: two more columns, the joint method on a three-frame sequence ending at each view
// (the camera 2 and 4 cm higher, 1 and 2 cm off, turned 0.6 and 1.1 deg before it, 1/30 s apart):
// PadPerception searching every frame whole, and PadPerception with the tracking of the perception
// config (the last frame searched in the predicted region). Their difference is tracking's alone.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "deckland/landing_pipeline.h"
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
  double quad_sigma = 0.0;
  bool no_refine = false;
  app.add_option("--quad-sigma", quad_sigma, "AprilTag quad_sigma, px")
      ->check(CLI::Range(0.0, 10.0));
  app.add_flag("--no-refine-edges", no_refine, "AprilTag refine_edges off");
  bool sequences = false;
  std::string perception_path;
  app.add_flag("--sequences", sequences,
               "also the joint method on three-frame sequences, whole-frame and tracked");
  app.add_option("--perception", perception_path, "perception config of the tracked column")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);

  const deckland::PadLayout pad = deckland::loadPadLayout(pad_path);
  const deckland::CameraModel cam = deckland::loadCameraModel(cam_path);
  deckland::DetectorConfig dcfg;
  dcfg.decimation = decimation;
  dcfg.quad_sigma = quad_sigma;
  dcfg.refine_edges = !no_refine;
  deckland::TagDetector detector(pad, cam, dcfg);
  const deckland::PadMethod methods[2] = {deckland::PadMethod::kAreaWeighted,
                                          deckland::PadMethod::kJoint};
  std::vector<deckland::PadEstimator> estimators;
  for (auto m : methods) {
    deckland::PadEstimatorConfig c;
    c.method = m;
    estimators.emplace_back(pad, cam, c);
  }
  deckland::PerceptionConfig pcfg = perception_path.empty()
                                        ? deckland::PerceptionConfig{}
                                        : deckland::loadPerceptionConfig(perception_path);
  pcfg.tracking.enabled = true;
  pcfg.detector = dcfg;
  pcfg.estimator.method = deckland::PadMethod::kJoint;
  deckland::PadPerception seq_whole(pad, cam, pcfg.detector, pcfg.estimator);
  deckland::PadPerception seq_tracked(pad, cam, pcfg.detector, pcfg.estimator, pcfg.tracking);
  int seq_in_region = 0;
  const int columns = sequences ? 4 : 2;
  const char* names[4] = {"area_weighted", "joint", "joint seq.", "joint tracked"};
  Tally tally[4];
  int ineligible = 0;
  int view_index = -1;
  for (const auto& v : deckland_bench::sweepViews(n, seed)) {
    ++view_index;
    const Eigen::Isometry3d truth = v.cMp();
    if (biggestWholeTagPx(pad, cam, truth) < 25.0) {
      ++ineligible;
      continue;
    }
    const deckland::GrayImage image = deckland_bench::renderSweepView(pad, cam, v);
    const auto dets = detector.detect(image.view());
    deckland::PadEstimate seq[2];
    if (sequences) {
      seq_whole.reset();
      seq_tracked.reset();
      for (int back = 2; back >= 1; --back) {
        deckland_bench::SweepView b = v;
        b.height_m += 0.02 * back;
        b.aim_x_m += 0.01 * back;
        b.yaw_rad += 0.01 * back;
        b.seed += 1000003u * back;
        const deckland::GrayImage im = deckland_bench::renderSweepView(pad, cam, b);
        seq_whole.process(im.view(), -back / 30.0);
        seq_tracked.process(im.view(), -back / 30.0);
      }
      seq[0] = seq_whole.process(image.view(), 0.0);
      seq[1] = seq_tracked.process(image.view(), 0.0);
      seq_in_region += seq_tracked.lastPlan().inRegion() ? 1 : 0;
    }
    const double range = truth.translation().norm();
    for (int k = 0; k < columns; ++k) {
      Tally& t = tally[k];
      ++t.eligible;
      const deckland::PadEstimate e = k < 2 ? estimators[k].estimate(dets, 0.0) : seq[k - 2];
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
            view_index, names[k], v.height_m, v.off_nadir_rad * 180 / M_PI, range, ang,
            int(e.reliable));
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
  if (sequences)
    std::printf("sequences: the last frame searched in the predicted region in %d of %d views\n",
                seq_in_region, n - ineligible);
  std::printf("%-46s", "figure");
  for (int k = 0; k < columns; ++k) std::printf(" %14s", names[k]);
  std::printf(" target\n");
  // One row: a figure of each column.
  auto rowOf = [&](const char* name, auto&& figure, const char* target,
                   const char* fmt = "%14.2f") {
    std::printf("%-46s", name);
    for (int k = 0; k < columns; ++k) {
      std::printf(" ");
      std::printf(fmt, figure(tally[k]));
    }
    std::printf(" %s\n", target);
  };
  auto pct = [](int a, int b) { return b ? 100.0 * a / b : std::nan(""); };
  rowOf(
      "found, % of eligible views", [&](const Tally& t) { return pct(t.found, t.eligible); },
      ">= 95");
  rowOf(
      "reliable, % of eligible views", [&](const Tally& t) { return pct(t.reliable, t.eligible); },
      "");
  rowOf(
      "p95 position error, range <= 2 m, reliable, cm",
      [](const Tally& t) { return 100 * percentile(t.pos_near, 95); }, "<= 1.0");
  rowOf(
      "p95 position error, 2 < range <= 4 m, rel., cm",
      [](const Tally& t) { return 100 * percentile(t.pos_far, 95); }, "<= 2.5");
  rowOf(
      "p95 orientation error, reliable, deg", [](const Tally& t) { return percentile(t.ang, 95); },
      "<= 1.0");
  rowOf(
      "p95 position error, range <= 2 m, all found, cm",
      [](const Tally& t) { return 100 * percentile(t.pos_near_all, 95); }, "");
  rowOf(
      "p95 position error, 2 < range <= 4 m, all, cm",
      [](const Tally& t) { return 100 * percentile(t.pos_far_all, 95); }, "");
  rowOf(
      "p95 orientation error, all found, deg",
      [](const Tally& t) { return percentile(t.ang_all, 95); }, "");
  rowOf(
      "flipped (> 10 deg) among all found",
      [](const Tally& t) { return static_cast<double>(t.flipped_any); }, "", "%14.0f");
  rowOf(
      "flipped (> 10 deg) reported reliable",
      [](const Tally& t) { return static_cast<double>(t.flipped_reliable); }, "0", "%14.0f");
  std::printf(
      "(views with range > 4 m are counted in found and orientation, not in the position bands)\n");

  if (!json_path.empty()) {
    nlohmann::json j;
    j["views"] = n;
    j["seed"] = seed;
    j["eligible"] = n - ineligible;
    const char* keys[4] = {"area_weighted", "joint", "joint_sequence", "joint_tracked"};
    for (int k = 0; k < columns; ++k) {
      const Tally& t = tally[k];
      nlohmann::json m;
      m["found_pct"] = pct(t.found, t.eligible);
      m["reliable_pct"] = pct(t.reliable, t.eligible);
      m["p95_position_error_m_range_le_2m"] = percentile(t.pos_near, 95);
      m["p95_position_error_m_range_2_4m"] = percentile(t.pos_far, 95);
      m["p95_orientation_error_deg"] = percentile(t.ang, 95);
      m["flipped_reported_reliable"] = t.flipped_reliable;
      j[keys[k]] = m;
    }
    std::ofstream(json_path) << j.dump(2) << "\n";
  }
  return 0;
}
