// deckland_estimate --pad PAD.yaml --camera CAMERA.yaml IMAGE...
//
// Perception on still images (docs/architecture.md): one JSON object a line for each image, in the
// order given: `image`, `tags` (ids seen), `pose` (the pad frame in the camera optical frame,
// `t` [x, y, z] m and `q` [w, x, y, z]) or null when the pad is not found, `method`; plus
// `reliable`, `reprojection_error_px` and `tags_used`.
//
// Exit codes: 0 every image was read and processed; 1 some image could not be read or did not fit
// the camera (its line carries `error` and a null pose; the others are still processed);
// 2 a bad pad or camera file or option value; CLI11's own codes for malformed arguments.
#include <visp3/core/vpException.h>
#include <visp3/core/vpImage.h>
#include <visp3/io/vpImageIo.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "deckland/input_error.h"
#include "deckland/perception/pad_estimator.h"
#include "estimate_json.h"

int main(int argc, char** argv) {
  CLI::App app{"deckland_estimate: the pad's pose in still images, one JSON line per image"};
  std::string pad_path, camera_path, method_name = "joint";
  std::vector<std::string> images;
  deckland::DetectorConfig dcfg;
  deckland::PadEstimatorConfig ecfg;
  bool sequence = false;
  app.add_option("--pad", pad_path, "pad layout YAML (docs/architecture.md)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--camera", camera_path, "camera calibration YAML (ROS camera_calibration)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--method", method_name, "pad-centre estimator")
      ->check(CLI::IsMember({"joint", "area_weighted"}))
      ->capture_default_str();
  app.add_option("--decimation", dcfg.decimation, "AprilTag quad_decimate (1 .. 8)")
      ->capture_default_str();
  app.add_option("--threads", dcfg.threads, "AprilTag worker threads")->capture_default_str();
  app.add_option("--min-margin", dcfg.min_decision_margin,
                 "drop detections under this decision margin, grey levels")
      ->capture_default_str();
  app.add_option("--max-reprojection-error", ecfg.max_reprojection_error_px,
                 "an estimate above this RMS error (px) is not reliable")
      ->capture_default_str();
  app.add_flag(
      "--sequence", sequence,
      "the images are consecutive frames: each estimate may use the previous one to settle "
      "the planar ambiguity (default: every image on its own)");
  app.add_option("images", images, "PNG, JPEG or PGM images (colour is converted to grey)")
      ->required();
  CLI11_PARSE(app, argc, argv);
  ecfg.method =
      method_name == "joint" ? deckland::PadMethod::kJoint : deckland::PadMethod::kAreaWeighted;

  std::unique_ptr<deckland::PadPerception> perception;
  try {
    const deckland::PadLayout pad = deckland::loadPadLayout(pad_path);
    const deckland::CameraModel camera = deckland::loadCameraModel(camera_path);
    perception = std::make_unique<deckland::PadPerception>(pad, camera, dcfg, ecfg);
  } catch (const deckland::InputError& e) {
    std::cerr << "deckland_estimate: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "deckland_estimate: " << e.what() << "\n";
    return 2;
  }

  int failed = 0;
  double stamp_s = 0.0;
  for (const std::string& path : images) {
    if (!sequence) perception->reset();
    vpImage<unsigned char> I;
    std::string error;
    try {
      vpImageIo::read(I, path);
      if (I.getWidth() == 0 || I.getHeight() == 0) error = "cannot read the image (empty)";
    } catch (const vpException& e) {
      error = std::string("cannot read the image: ") + e.what();
    } catch (const std::exception& e) {
      error = std::string("cannot read the image: ") + e.what();
    }
    if (error.empty()) {
      try {
        const deckland::GrayImageView view{I.bitmap, static_cast<int>(I.getWidth()),
                                           static_cast<int>(I.getHeight()),
                                           static_cast<int>(I.getWidth())};
        const deckland::PadEstimate est = perception->process(view, stamp_s);
        std::cout << deckland_tools::estimateJson(path, perception->lastDetections(), est).dump()
                  << "\n";
      } catch (const deckland::InputError& e) {
        error = e.what();
      }
    }
    if (!error.empty()) {
      ++failed;
      std::cerr << "deckland_estimate: " << path << ": " << error << "\n";
      std::cout << deckland_tools::errorJson(path, ecfg.method, error).dump() << "\n";
    }
    std::cout.flush();
    stamp_s += 1.0 / 30.0;  // --sequence: frames taken as 30 Hz apart
  }
  return failed ? 1 : 0;
}
