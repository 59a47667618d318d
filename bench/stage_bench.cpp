// stage_bench: the cost of each stage of a closed-loop landing, as ratios to the bare AprilTag
// detector on the same frames.
//
//   stage_bench --scenario S.yaml [--seeds N] [--camera-noise SIGMA] [--camera-blur PX]
//               [--no-tracking] [--perception perception.yaml] [--camera camera.yaml]
//
// Flies N landings of the scenario with the library's pipeline (as LibraryPilot does) and times,
// with the thread's CPU clock, each call the pilot makes:
//   perception   LandingPipeline::addImage(): AprilTag detection, per-tag poses, pad fusion
//   range        LandingPipeline::addRange(): the range filter of eq. (2)
//   state        LandingPipeline::addVehicleState()
//   guidance     LandingPipeline::step(): pad in the world, the state machine, the laws, the
//   mission
// and, on every frame the pilot receives, the bare libapriltag detector (tag36h11, the same
// decimation, one thread, as TagDetector configures it): the baseline. Then, from the ground truth
// the runs recorded (RunOptions::on_truth, never given to the pilot), it times the simulator's own
// stages on the same states: rendering a frame (OSMesa + distortion remap) and one physics step
// (Bullet world, autopilot model, contacts) with a hover setpoint.
// Prints microseconds per call, calls per simulated second, and each stage's cost per simulated
// second as a ratio to the bare detector's. Then `perception/bare R`: the pipeline's perception
// (addImage) against the bare full-frame detector on the same frames, with the found rate and the
// poses of the pipeline's perception compared with a whole-frame search of every frame
// (PerceptionCheck; a frame the pipeline did not search counts as not found, and the frames not
// searched where the whole-frame search found the pad are counted). --camera-noise and
// --camera-blur set the scenario's camera noise and blur;
// --no-tracking searches every frame whole. Last, render/floor: the simulator's frame against a
// bare OSMesa render of the same scene (renderFloor below).
#include <CLI/CLI.hpp>
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

#include "deckland/guidance/mission.h"
#include "deckland/landing_pipeline.h"
#include "deckland_sim/pad_scene.h"
#include "deckland_sim/pilot.h"
#include "deckland_sim/renderer.h"
#include "deckland_sim/run.h"
#include "deckland_sim/scenario.h"
#include "deckland_sim/sea.h"
#include "deckland_sim/world.h"

using namespace deckland;
using namespace deckland::sim;

namespace {

double threadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// The process' CPU time: with LP_NUM_THREADS > 0 llvmpipe rasterises in worker threads.
double processCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Stage {
  const char* name;
  double cpu_s = 0;
  long calls = 0;
};

struct Stages {
  Stage perception{"perception (addImage)"}, range{"range filter (addRange)"},
      state{"state input (addVehicleState)"}, guidance{"guidance (step)"},
      bare{"bare AprilTag detector"}, render{"rendering a frame"}, physics{"physics step"};
};

template <class F>
void timed(Stage& s, F&& f) {
  const double t0 = threadCpuS();
  f();
  s.cpu_s += threadCpuS() - t0;
  ++s.calls;
}

// The pipeline's estimate of each frame against a whole-frame search of the same frame (untimed):
// found rates, pose differences, frames flipped (> 10 deg apart), and the longest run of frames
// that the whole-frame search found and the pipeline did not.
class PerceptionCheck {
 public:
  void begin(const PilotContext& ctx, const DetectorConfig& detector,
             const PadEstimatorConfig& estimator) {
    full_ = std::make_unique<PadPerception>(ctx.pad, ctx.camera, detector, estimator);
    run_ = 0;
  }
  void frame(const GrayImageView& image, double stamp_s, const PadEstimate& pipeline,
             const PadPerception& tracked, double cpu_s, double bare_s) {
    const PadEstimate full = full_->process(image, stamp_s);
    const SearchPlan& plan = tracked.lastPlan();
    const int k = !plan.searched() ? 3 : plan.inRegion() ? 0 : (full.found ? 1 : 2);
    kind_s_[k] += cpu_s;
    kind_bare_s_[k] += bare_s;
    ++kind_n_[k];
    ++frames_;
    found_full_ += full.found;
    found_pipeline_ += pipeline.found;
    regions_ += plan.inRegion() ? 1 : 0;
    skipped_found_ += !plan.searched() && full.found;
    second_searches_ += tracked.lastPlan().reason == SearchReason::kRegionGaveNone;
    if (full.found && !pipeline.found) {
      longest_miss_ = std::max(longest_miss_, ++run_);
    } else {
      run_ = 0;
    }
    if (full.found && pipeline.found) {
      const double dp = (full.cMp.translation() - pipeline.cMp.translation()).norm();
      const double da =
          Eigen::AngleAxisd(full.cMp.linear().transpose() * pipeline.cMp.linear()).angle();
      dpos_m_.push_back(dp);
      dang_rad_.push_back(da);
      flips_ += da > 10.0 * M_PI / 180.0;
    }
  }
  void print(double perception_s, double bare_s, const char* frames_kind) const {
    auto p95 = [](std::vector<double> v) {
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      return v[static_cast<std::size_t>(0.95 * (v.size() - 1))];
    };
    std::printf(
        "%ld frames (%s): found %.2f %% (whole-frame search %.2f %%), searched in the region %.1f "
        "%%, searched again whole %.1f %%, not searched %.1f %% (%ld of them with the pad found by "
        "the whole-frame search); against the whole-frame search: p95 position %.3f mm, p95 "
        "rotation %.4f deg, flipped %d, longest run of frames it found and the pipeline did not "
        "%d\n",
        frames_, frames_kind, 100.0 * found_pipeline_ / std::max(1L, frames_),
        100.0 * found_full_ / std::max(1L, frames_), 100.0 * regions_ / std::max(1L, frames_),
        100.0 * second_searches_ / std::max(1L, frames_),
        100.0 * kind_n_[3] / std::max(1L, frames_), skipped_found_, 1e3 * p95(dpos_m_),
        p95(dang_rad_) * 180.0 / M_PI, flips_, longest_miss_);
    const char* names[4] = {"searched in the region", "searched whole, pad found",
                            "searched whole, no pad", "not searched"};
    for (int k = 0; k < 4; ++k)
      std::printf("  %-28s %6ld frames, %8.1f us a frame, %.3f x the bare detector on them\n",
                  names[k], kind_n_[k], 1e6 * kind_s_[k] / std::max(1L, kind_n_[k]),
                  kind_s_[k] / std::max(1e-12, kind_bare_s_[k]));
    std::printf("perception/bare %.3f\n", perception_s / bare_s);
  }

 private:
  std::unique_ptr<PadPerception> full_;
  long frames_ = 0, found_full_ = 0, found_pipeline_ = 0, regions_ = 0, second_searches_ = 0,
       skipped_found_ = 0;
  int flips_ = 0, longest_miss_ = 0, run_ = 0;
  double kind_s_[4] = {0, 0, 0, 0}, kind_bare_s_[4] = {0, 0, 0, 0};
  long kind_n_[4] = {0, 0, 0, 0};
  std::vector<double> dpos_m_, dang_rad_;
};

class TimingPilot : public Pilot {
 public:
  TimingPilot(const PilotContext& ctx, Stages* st, const PerceptionConfig& perception,
              PerceptionCheck* check)
      : st_(st), check_(check) {
    LandingPipelineConfig config;
    config.bMc = ctx.bMc;
    config.perception = perception;
    pipeline_ = std::make_unique<LandingPipeline>(ctx.pad, ctx.camera,
                                                  loadMission(ctx.scenario->mission), config);
    check_->begin(ctx, perception.detector, perception.estimator);
    // The bare detector with the settings the pipeline's detector has.
    const DetectorConfig& d = perception.detector;
    family_ = tag36h11_create();
    td_ = apriltag_detector_create();
    apriltag_detector_add_family_bits(td_, family_, 2);
    td_->quad_decimate = static_cast<float>(d.decimation);
    td_->quad_sigma = static_cast<float>(d.quad_sigma);
    td_->nthreads = d.threads;
    td_->refine_edges = d.refine_edges;
    td_->decode_sharpening = d.decode_sharpening;
  }
  ~TimingPilot() override {
    apriltag_detector_destroy(td_);
    tag36h11_destroy(family_);
  }
  Setpoint step(const SensorFrame& in) override {
    timed(st_->state, [&] { pipeline_->addVehicleState(in.state); });
    for (const RangeReading& r : in.ranges)
      timed(st_->range, [&] { pipeline_->addRange(r.stamp_s, r.range_m); });
    for (const CameraFrame& f : in.images) {
      const double p0 = st_->perception.cpu_s, b0 = st_->bare.cpu_s;
      timed(st_->perception, [&] { pipeline_->addImage(f.image.view(), f.stamp_s); });
      image_u8_t im{f.image.width, f.image.height, f.image.width,
                    const_cast<std::uint8_t*>(f.image.pixels.data())};
      timed(st_->bare, [&] { apriltag_detections_destroy(apriltag_detector_detect(td_, &im)); });
      check_->frame(f.image.view(), f.stamp_s, pipeline_->lastFrameEstimate(),
                    pipeline_->perception(), st_->perception.cpu_s - p0, st_->bare.cpu_s - b0);
    }
    if (in.announced_pad) pipeline_->setApproximatePad(in.announced_pad->position_w);
    std::optional<MissionOutput> out;
    timed(st_->guidance, [&] { out = pipeline_->step(in.t_s); });
    if (out) {
      last_ = out->setpoint;
      state_ = out->phase;
    } else if (last_.stamp_s == 0) {
      last_.position_w = in.state.position_w;
    }
    return last_;
  }
  std::string stateName() const override { return state_; }
  int aborts() const override { return 0; }

 private:
  Stages* st_;
  PerceptionCheck* check_;
  std::unique_ptr<LandingPipeline> pipeline_;
  apriltag_family_t* family_;
  apriltag_detector_t* td_;
  Setpoint last_;
  std::string state_ = "initialization";
};

// render/floor: the simulator's frame (Renderer::render: the canvas, the distortion remap, the
// grey read-back, noise and blur if the scenario has them) against a bare OSMesa render of the same
// scene (PadScene) with the same settings (llvmpipe's threads, the camera's K) straight into
// OSMesa's own RGBA buffer at the camera's size, undistorted: what OSMesa alone costs for the
// frame. On the recorded states of the landings (at most 1000), in blocks of 20 frames taking
// turns, so that the machine's load falls on both alike; timed with the process' CPU clock, which
// counts llvmpipe's worker threads when LP_NUM_THREADS asks for them. Both draw the scene as
// PadScene does, without the sea cells the deck top hides or out of view; the bare render is also
// timed with all the sea drawn (PadScene::setSeaCulling(false)), frame by frame in turn with the
// first, and the two bare frames are compared pixel for pixel.
struct RenderFloor {
  double frame_s = 0, bare_s = 0, bare_whole_sea_s = 0;
  long frames = 0, hidden_cells = 0, out_of_view_cells = 0, frames_differing = 0;
};

RenderFloor renderFloor(const Scenario& sc, const std::vector<WorldTruth>& truths, Stage* frame) {
  const PadLayout pad = loadPadLayout(sc.pad);
  const CameraModel cam = loadCameraModel(sc.camera);
  RenderOptions ro;
  ro.deck_size_m = sc.vessel.deck_size_m;
  ro.noise_std = sc.camera_sim.noise_std;
  ro.blur_sigma_px = sc.camera_sim.blur_sigma_px;
  Renderer renderer(cam, pad, ro);  // (sets LP_NUM_THREADS for both, as in the simulator)
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(cam.width_px) * cam.height_px * 4);
  OSMesaContext bare = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  if (!bare || !OSMesaMakeCurrent(bare, rgba.data(), GL_UNSIGNED_BYTE, cam.width_px, cam.height_px))
    throw std::runtime_error("OSMesa: cannot create a context");
  auto scene = std::make_unique<PadScene>(pad, sc.vessel.deck_size_m);
  auto whole_sea = std::make_unique<PadScene>(pad, sc.vessel.deck_size_m);
  whole_sea->setSeaCulling(false);
  std::vector<std::uint8_t> culled(rgba.size());
  PadScene::setProjection(cam, 0, 0, cam.width_px, cam.height_px, false);
  const Eigen::Isometry3d bMc = downwardCameraMount(sc.camera_sim.position_b);
  std::vector<std::pair<Eigen::Isometry3d, Eigen::Isometry3d>> views;  // (wMc, wMd)
  const std::size_t stride = std::max<std::size_t>(1, truths.size() / 1000);
  for (std::size_t i = 0; i < truths.size(); i += stride) {
    Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
    wMb.linear() = truths[i].quad.q_wb.toRotationMatrix();
    wMb.translation() = truths[i].quad.position_w;
    views.emplace_back(wMb * bMc, truths[i].deck.wMd);
  }
  RenderFloor r;
  long checksum = 0;
  const std::size_t block = 20;
  for (std::size_t b = 0; b < views.size(); b += block) {
    const std::size_t e = std::min(views.size(), b + block);
    for (std::size_t i = b; i < e; ++i) {
      const double t0 = processCpuS();
      const GrayImage img = renderer.render(views[i].first, views[i].second);
      const double dt = processCpuS() - t0;
      r.frame_s += dt;
      frame->cpu_s += dt;
      ++frame->calls;
      checksum += img.pixels[img.pixels.size() / 2];
    }
    OSMesaMakeCurrent(bare, rgba.data(), GL_UNSIGNED_BYTE, cam.width_px, cam.height_px);
    for (std::size_t i = b; i < e; ++i) {
      double t0 = processCpuS();
      scene->draw(views[i].first, views[i].second);
      glFinish();
      r.bare_s += processCpuS() - t0;
      checksum += rgba[rgba.size() / 2];
      r.hidden_cells += scene->hiddenSeaCells();
      r.out_of_view_cells += scene->outOfViewSeaCells();
      culled = rgba;
      t0 = processCpuS();
      whole_sea->draw(views[i].first, views[i].second);
      glFinish();
      r.bare_whole_sea_s += processCpuS() - t0;
      r.frames_differing += culled != rgba;
    }
    r.frames += static_cast<long>(e - b);
  }
  scene.reset();
  whole_sea.reset();
  OSMesaDestroyContext(bare);
  std::printf("(render checksum %ld)\n", checksum);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"per-stage cost of a closed-loop landing"};
  std::string scenario;
  int seeds = 2;
  app.add_option("--scenario", scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  app.add_option("--seeds", seeds, "seeds 1..N")->check(CLI::PositiveNumber);
  double camera_noise = -1, camera_blur = -1;
  bool no_tracking = false;
  app.add_option("--camera-noise", camera_noise, "camera pixel noise sigma, grey levels")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--camera-blur", camera_blur, "camera blur sigma, px")
      ->check(CLI::Range(0.0, 10.0));
  app.add_flag("--no-tracking", no_tracking, "search every frame whole");
  std::string perception_path, camera_path;
  app.add_option("--camera", camera_path, "camera calibration instead of the scenario's")
      ->check(CLI::ExistingFile);
  app.add_option("--perception", perception_path, "perception config (default: the defaults)")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  Scenario base = loadScenario(scenario);
  if (!camera_path.empty()) base.camera = camera_path;
  if (camera_noise >= 0) base.camera_sim.noise_std = camera_noise;
  if (camera_blur >= 0) base.camera_sim.blur_sigma_px = camera_blur;
  PerceptionConfig perception =
      perception_path.empty() ? PerceptionConfig{} : loadPerceptionConfig(perception_path);
  perception.tracking.enabled = perception.tracking.enabled && !no_tracking;
  PerceptionCheck check;
  Stages st;
  RenderFloor floor;
  double sim_s = 0;
  int landed = 0;
  std::vector<WorldTruth> truths;
  for (int s = 1; s <= seeds; ++s) {
    Scenario sc = base;
    sc.seed = s;
    RunOptions ro;
    ro.on_truth = [&](const WorldTruth& t) { truths.push_back(t); };
    const Outcome o = runLanding(
        sc,
        [&](const PilotContext& c) {
          return std::make_unique<TimingPilot>(c, &st, perception, &check);
        },
        ro);
    sim_s += o.sim_time_s;
    landed += o.landed;
  }
  // The simulator's stages on the recorded states: one frame per control step recorded, at most
  // 1000.
  {
    const PadLayout pad = loadPadLayout(base.pad);
    floor = renderFloor(base, truths, &st.render);
    SeaMotion sea(base.sea, base.vessel, base.time_limit_s + 10, 1);
    World world(base, sea, pad.size_m / 2);
    Setpoint hover;
    hover.position_w = base.quad.start + Eigen::Vector3d(0, 0, 3);
    const int steps = static_cast<int>(20.0 * base.physics_rate_hz);
    for (int i = 0; i < steps; ++i) timed(st.physics, [&] { world.step(hover); });
  }
  std::printf(
      "scenario %s, seeds 1-%d (%d landed), %.1f s simulated, camera %.0f Hz, physics %.0f Hz, "
      "control %.0f Hz\n",
      scenario.c_str(), seeds, landed, sim_s, base.camera_sim.rate_hz, base.physics_rate_hz,
      base.control_rate_hz);
  // Calls per simulated second: the pilot's stages as counted; rendering at the camera rate,
  // physics at the physics rate.
  const double bare_per_s = st.bare.cpu_s / sim_s;
  std::printf("%-32s %12s %14s %16s %12s\n", "stage", "us per call", "calls per sim s",
              "cpu ms per sim s", "vs bare det");
  auto print = [&](const Stage& s, double calls_per_s) {
    const double us = s.calls ? 1e6 * s.cpu_s / s.calls : 0.0;
    const double per_s = us * 1e-6 * calls_per_s;
    std::printf("%-32s %12.1f %14.1f %16.3f %12.3f\n", s.name, us, calls_per_s, per_s * 1e3,
                per_s / bare_per_s);
  };
  print(st.bare, st.bare.calls / sim_s);
  print(st.perception, st.perception.calls / sim_s);
  print(st.range, st.range.calls / sim_s);
  print(st.state, st.state.calls / sim_s);
  print(st.guidance, st.guidance.calls / sim_s);
  print(st.render, base.camera_sim.rate_hz);
  print(st.physics, base.physics_rate_hz);
  char kind[96];
  std::snprintf(kind, sizeof kind, "camera noise %.1f, blur %.1f px, tracking %s",
                base.camera_sim.noise_std, base.camera_sim.blur_sigma_px,
                perception.tracking.enabled ? "on" : "off");
  check.print(st.perception.cpu_s, st.bare.cpu_s, kind);
  std::printf(
      "render/floor %.3f  (the simulator's frame %.3f ms, a bare OSMesa render %.3f ms, %ld "
      "frames each, interleaved)\n",
      floor.frame_s / floor.bare_s, 1e3 * floor.frame_s / floor.frames,
      1e3 * floor.bare_s / floor.frames, floor.frames);
  std::printf(
      "sea left out: %.1f cells a frame hidden by the deck, %.1f out of view (of 576); the bare "
      "render %.3f ms with all the sea drawn, %.3f without (%.3f), %ld frames differing\n",
      static_cast<double>(floor.hidden_cells) / floor.frames,
      static_cast<double>(floor.out_of_view_cells) / floor.frames,
      1e3 * floor.bare_whole_sea_s / floor.frames, 1e3 * floor.bare_s / floor.frames,
      floor.bare_s / floor.bare_whole_sea_s, floor.frames_differing);
  return 0;
}
