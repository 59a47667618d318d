// deckland_demo_views --pad PAD.yaml --camera CAMERA.yaml --out DIR
//
// Renders the pad at a handful of known poses (high, low, oblique, cut by the image border, only
// the centre tag in view) with deckland's CPU renderer, writes them as DIR/<view>.png, runs the
// estimator on each with both methods and prints estimate against ground truth. Also writes
// DIR/estimates.jsonl (deckland_estimate's lines, one per view and method) and
// DIR/ground_truth.jsonl (view, cMp as `pose`). The preview job of scripts/demo.
#include <visp3/core/vpImage.h>
#include <visp3/io/vpImageIo.h>

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "deckland/input_error.h"
#include "deckland/perception/pad_estimator.h"
#include "deckland/perception/synthetic_view.h"
#include "estimate_json.h"

namespace {

struct DemoView {
  const char* name;
  const char* what;
  double height_m, aim_x_m, aim_y_m, off_nadir_deg, azimuth_deg, yaw_deg;
};

constexpr double kDeg = M_PI / 180.0;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"deckland_demo_views: the estimator on rendered views of the pad at known poses"};
  std::string pad_path, camera_path, out_dir;
  double noise = 2.0, blur = 0.5;
  app.add_option("--pad", pad_path, "pad layout YAML")->required()->check(CLI::ExistingFile);
  app.add_option("--camera", camera_path, "camera calibration YAML")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "output directory (created if missing)")->required();
  app.add_option("--noise", noise, "image noise, grey levels (sigma)")->capture_default_str();
  app.add_option("--blur", blur, "image blur, pixels (sigma)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  deckland::PadLayout pad;
  deckland::CameraModel camera;
  try {
    pad = deckland::loadPadLayout(pad_path);
    camera = deckland::loadCameraModel(camera_path);
    std::filesystem::create_directories(out_dir);
  } catch (const std::exception& e) {
    std::cerr << "deckland_demo_views: " << e.what() << "\n";
    return 2;
  }
  const DemoView views[] = {
      {"high_4m", "4 m up, nadir: the big tags at ~26 px", 4.0, 0.0, 0.0, 0, 0, 15},
      {"mid_2m_oblique", "2 m up, 25 deg off nadir", 2.0, 0.05, -0.05, 25, 40, -30},
      {"low_0m8", "0.8 m up, slightly tilted", 0.8, 0.02, 0.03, 6, 200, 70},
      {"border_cut_1m2", "1.2 m up, half the pad out of the image", 1.2, 0.0, 0.5, 5, 90, 0},
      {"centre_tag_only_0m3", "0.3 m up: only the centre tag fits", 0.3, 0.0, 0.0, 3, 120, 10},
      {"oblique_3m_30deg", "3 m up, 30 deg off nadir", 3.0, -0.1, 0.1, 30, 250, 100},
  };
  std::ofstream estimates(out_dir + "/estimates.jsonl"), truth_out(out_dir + "/ground_truth.jsonl");
  if (!estimates || !truth_out) {
    std::cerr << "deckland_demo_views: cannot write in " << out_dir << "\n";
    return 2;
  }
  std::printf("%-20s %-13s %-11s %-8s %9s %9s %10s %s\n", "view", "method", "tags", "reliable",
              "range_m", "pos_err_cm", "angle_err_deg", "");
  try {
    for (const DemoView& v : views) {
      const Eigen::Isometry3d cMp =
          deckland::aimedPose(v.height_m, v.aim_x_m, v.aim_y_m, v.off_nadir_deg * kDeg,
                              v.azimuth_deg * kDeg, v.yaw_deg * kDeg);
      deckland::SyntheticViewConfig cfg;
      cfg.noise_sigma = noise;
      cfg.blur_sigma_px = blur;
      const deckland::GrayImage im = deckland::renderPadView(pad, camera, cMp, cfg);
      const std::string png = out_dir + "/" + v.name + ".png";
      vpImage<unsigned char> I(const_cast<unsigned char*>(im.pixels.data()), im.height, im.width,
                               false);
      vpImageIo::write(I, png);
      truth_out << nlohmann::json{{"image", png},
                                  {"view", v.name},
                                  {"what", v.what},
                                  {"pose", deckland_tools::poseJson(cMp)}}
                       .dump()
                << "\n";
      for (deckland::PadMethod m :
           {deckland::PadMethod::kJoint, deckland::PadMethod::kAreaWeighted}) {
        deckland::PadEstimatorConfig ecfg;
        ecfg.method = m;
        deckland::PadPerception perception(pad, camera, {}, ecfg);
        const deckland::PadEstimate est = perception.process(im.view(), 0.0);
        estimates << deckland_tools::estimateJson(png, perception.lastDetections(), est).dump()
                  << "\n";
        std::string tags;
        for (const auto& d : perception.lastDetections())
          tags += (tags.empty() ? "" : ",") + std::to_string(d.id);
        if (!est.found) {
          std::printf("%-20s %-13s %-11s %-8s %9.2f %9s %10s\n", v.name,
                      deckland::toString(m).c_str(), tags.empty() ? "-" : tags.c_str(), "-",
                      cMp.translation().norm(), "not found", "");
          continue;
        }
        const double pos_cm = 100.0 * (est.cMp.translation() - cMp.translation()).norm();
        const double ang_deg =
            Eigen::AngleAxisd(est.cMp.linear().transpose() * cMp.linear()).angle() / kDeg;
        std::printf("%-20s %-13s %-11s %-8s %9.2f %9.2f %10.2f\n", v.name,
                    deckland::toString(m).c_str(), tags.c_str(), est.reliable ? "yes" : "no",
                    cMp.translation().norm(), pos_cm, ang_deg);
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "deckland_demo_views: " << e.what() << "\n";
    return 1;
  }
  std::printf(
      "views: %s/*.png; estimates: %s/estimates.jsonl; ground truth: %s/ground_truth.jsonl\n",
      out_dir.c_str(), out_dir.c_str(), out_dir.c_str());
  return 0;
}
