// Per-frame cost of deckland's perception against the bare AprilTag detector (Debian libapriltag)
// on the same 640x480 rendered frames, same decimation and threads. Reports figures, asserts
// nothing.
//
//   bench_perception [--frames N] [--rounds R] [--decimation D] [--threads T] [--pad P] [--camera
//   C]
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag16h5.h>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpPoint.h>
#include <visp3/detection/vpDetectorAprilTag.h>
#include <visp3/vision/vpPose.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "deckland/perception/pad_estimator.h"
#include "deckland/perception/tag_detector.h"
#include "perception_views.h"

using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"deckland perception pipeline vs bare libapriltag detection"};
  std::string pad_path = DECKLAND_SOURCE_DIR "/config/pad.yaml";
  std::string cam_path = DECKLAND_SOURCE_DIR "/config/camera.yaml";
  int frames = 40, rounds = 15, threads = 1;
  double decimation = 2.0;
  unsigned seed = 5;
  app.add_option("--pad", pad_path, "pad layout YAML");
  app.add_option("--camera", cam_path, "camera calibration YAML");
  app.add_option("--frames", frames, "rendered frames")->check(CLI::Range(1, 10000));
  app.add_option("--rounds", rounds, "timing rounds (the median is reported)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--decimation", decimation, "AprilTag quad_decimate")->check(CLI::Range(1.0, 8.0));
  app.add_option("--threads", threads, "AprilTag threads")->check(CLI::Range(1, 64));
  app.add_option("--seed", seed, "seed of the views");
  double quad_sigma = 0.0;
  bool no_refine = false;
  app.add_option("--quad-sigma", quad_sigma, "AprilTag quad_sigma (every pipeline), px")
      ->check(CLI::Range(0.0, 10.0));
  app.add_flag("--no-refine-edges", no_refine, "AprilTag refine_edges off (every pipeline)");
  bool clean = false;
  app.add_flag("--clean", clean,
               "noise-free, sharp frames on a uniform sea (the cheapest for AprilTag)");
  CLI11_PARSE(app, argc, argv);

  const deckland::PadLayout pad = deckland::loadPadLayout(pad_path);
  const deckland::CameraModel cam = deckland::loadCameraModel(cam_path);
  if (pad.family != "tag36h11") {
    std::fprintf(stderr, "bench_perception: the bare detector is set up for tag36h11 only\n");
    return 2;
  }
  // Views the pad is in: 0.5 .. 4 m, up to 30 deg off nadir, the image centre near the pad centre.
  const auto views = deckland_bench::sweepViews(frames, seed, 0.5, 4.0, 30.0 * M_PI / 180.0, 0.15);
  std::vector<deckland::GrayImage> images;
  for (const auto& v : views) {
    if (!clean) {
      images.push_back(deckland_bench::renderSweepView(pad, cam, v));
      continue;
    }
    deckland::SyntheticViewConfig cfg;
    cfg.sea_texture = 0.0;
    images.push_back(deckland::renderPadView(pad, cam, v.cMp(), cfg));
  }

  // Bare Debian libapriltag, set up as TagDetector (and ViSP, for its bundled copy) set it up.
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family_bits(td, family, 2);
  td->quad_decimate = static_cast<float>(decimation);
  td->quad_sigma = static_cast<float>(quad_sigma);
  td->nthreads = threads;
  td->refine_edges = !no_refine;
  td->decode_sharpening = 0.25;

  deckland::DetectorConfig dcfg;
  dcfg.decimation = decimation;
  dcfg.threads = threads;
  dcfg.quad_sigma = quad_sigma;
  dcfg.refine_edges = !no_refine;
  deckland::TagDetector detector(pad, cam, dcfg);
  deckland::PadEstimatorConfig jcfg, acfg;
  jcfg.method = deckland::PadMethod::kJoint;
  acfg.method = deckland::PadMethod::kAreaWeighted;
  const deckland::PadEstimator joint(pad, cam, jcfg), area(pad, cam, acfg);

  vpDetectorAprilTag visp(vpDetectorAprilTag::TAG_36h11);
  visp.setAprilTagQuadDecimate(static_cast<float>(decimation));
  visp.setAprilTagNbThreads(threads);
  visp.setAprilTagQuadSigma(static_cast<float>(quad_sigma));
  visp.setAprilTagRefineEdges(!no_refine);

  long bare_tags = 0, deckland_tags = 0, found_joint = 0;
  std::vector<std::pair<std::string, std::function<void(const deckland::GrayImage&)>>> pipelines{
      {"bare libapriltag apriltag_detector_detect",
       [&](const deckland::GrayImage& im) {
         image_u8_t u8{im.width, im.height, im.width, const_cast<uint8_t*>(im.pixels.data())};
         zarray_t* dets = apriltag_detector_detect(td, &u8);
         bare_tags += zarray_size(dets);
         apriltag_detections_destroy(dets);
       }},
      {"ViSP vpDetectorAprilTag::detect only",
       [&](const deckland::GrayImage& im) {
         vpImage<unsigned char> I(const_cast<unsigned char*>(im.pixels.data()), im.height, im.width,
                                  false);
         visp.detect(I);
       }},
      {"deckland detection + per-tag poses",
       [&](const deckland::GrayImage& im) { deckland_tags += detector.detect(im.view()).size(); }},
      {"deckland whole pipeline, joint",
       [&](const deckland::GrayImage& im) {
         found_joint += joint.estimate(detector.detect(im.view()), 0.0).found ? 1 : 0;
       }},
      {"deckland whole pipeline, area_weighted",
       [&](const deckland::GrayImage& im) { area.estimate(detector.detect(im.view()), 0.0); }},
  };
  // Estimation alone, on detections made beforehand (the fusion's own cost).
  std::vector<std::vector<deckland::TagDetection>> cached;
  for (const auto& im : images) cached.push_back(detector.detect(im.view()));
  std::size_t frame_index = 0;
  pipelines.push_back(
      {"(part) joint estimate on cached detections",
       [&](const deckland::GrayImage&) { joint.estimate(cached[frame_index], 0.0); }});
  pipelines.push_back(
      {"(part) area_weighted estimate on cached dets",
       [&](const deckland::GrayImage&) { area.estimate(cached[frame_index], 0.0); }});
  // Interleaved: every pipeline runs on a frame before the next frame, so that the load of a shared
  // machine falls on all pipelines alike; per round, the total time of each over all frames.
  std::vector<std::vector<double>> per_frame_ms(pipelines.size());
  for (auto& [name, fn] : pipelines) fn(images[0]);  // warm-up
  bare_tags = deckland_tags = found_joint = 0;
  for (int r = 0; r < rounds; ++r) {
    std::vector<double> total_ms(pipelines.size(), 0.0);
    for (frame_index = 0; frame_index < images.size(); ++frame_index) {
      for (std::size_t p = 0; p < pipelines.size(); ++p) {
        const auto t0 = Clock::now();
        pipelines[p].second(images[frame_index]);
        total_ms[p] += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      }
    }
    for (std::size_t p = 0; p < pipelines.size(); ++p)
      per_frame_ms[p].push_back(total_ms[p] / images.size());
  }
  // vpPose::VIRTUAL_VS on the joint problem of each frame, for reference (not in the pipeline).
  std::vector<double> vvs_us;
  for (const auto& im : images) {
    const auto dets = detector.detect(im.view());
    const auto est = joint.estimate(dets, 0.0);
    if (!est.found) continue;
    std::vector<vpPoint> pts;
    for (const auto& d : dets) {
      const auto corners = pad.find(d.id)->cornersInPad();
      for (int c = 0; c < 4; ++c) {
        vpPoint p(corners[c].x(), corners[c].y(), corners[c].z());
        p.set_x((d.corners_ideal_px[c].x() - cam.cx) / cam.fx);
        p.set_y((d.corners_ideal_px[c].y() - cam.cy) / cam.fy);
        pts.push_back(p);
      }
    }
    vpHomogeneousMatrix cMo;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) cMo[i][j] = est.cMp.matrix()(i, j);
    const auto t0 = Clock::now();
    const int reps = 20;
    for (int k = 0; k < reps; ++k) {
      vpPose pose;
      pose.addPoints(pts);
      pose.setCovarianceComputation(true);
      vpHomogeneousMatrix m = cMo;
      pose.computePose(vpPose::VIRTUAL_VS, m);
    }
    vvs_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / reps);
  }

  std::printf(
      "deckland perception benchmark: %d %sframes %dx%d, decimation %.1f, threads %d, %d rounds\n",
      frames, clean ? "clean " : "", cam.width_px, cam.height_px, decimation, threads, rounds);
  std::printf("tags per frame: bare %.2f, deckland %.2f; pad found (joint) in %.1f %% of frames\n",
              double(bare_tags) / (double(frames) * rounds),
              double(deckland_tags) / (double(frames) * rounds),
              100.0 * found_joint / (double(frames) * rounds));
  // Two robust figures: the median over rounds of (pipeline / bare) within a round, and the ratio
  // of the fastest rounds (the least disturbed by other work on the machine).
  std::printf("%-46s %10s %10s %12s %12s\n", "pipeline", "median ms", "min ms", "x bare (med)",
              "x bare (min)");
  for (std::size_t p = 0; p < pipelines.size(); ++p) {
    std::vector<double> ratios;
    for (int r = 0; r < rounds; ++r) ratios.push_back(per_frame_ms[p][r] / per_frame_ms[0][r]);
    const double mn = *std::min_element(per_frame_ms[p].begin(), per_frame_ms[p].end());
    const double mn0 = *std::min_element(per_frame_ms[0].begin(), per_frame_ms[0].end());
    std::printf("%-46s %10.3f %10.3f %12.3f %12.3f\n", pipelines[p].first.c_str(),
                median(per_frame_ms[p]), mn, median(ratios), mn / mn0);
  }
  if (!vvs_us.empty())
    std::printf("(reference) vpPose VIRTUAL_VS on the joint problem: %.1f us per call\n",
                median(vvs_us));

  apriltag_detector_destroy(td);
  tag36h11_destroy(family);
  return 0;
}
