// sim_realtime_bench: real-time factor of deckland_sim's closed loop on this machine.
//
//   sim_realtime_bench --scenario S.yaml [--seeds N]
//
// For each of N seeds it runs the same landing three ways, in this process, one after the other:
//   no-render  the camera off (physics, sensors, pilot only): the baseline
//   render     camera frames rendered (OSMesa, 640x480 at the scenario's rate) and delivered
//   render+det rendered and run through the bare libapriltag detector (tag36h11, decimation 2,
//              one thread), standing in for perception until the library's pilot is plugged in
// and prints the real-time factor of each (simulated time over wall time, and over this process's
// CPU time, which shared, loaded machines disturb less), the wall-time factor's ratio to the
// baseline, and the CPU time per rendered frame beyond the baseline. The pilot is ScriptedPilot (the placeholder).
#include <CLI/CLI.hpp>
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <chrono>
#include <ctime>
#include <cstdio>

#include "deckland_sim/run.h"
#include "deckland_sim/scenario.h"

using namespace deckland::sim;

namespace {
// ScriptedPilot that also detects tags in every image it receives.
class DetectingPilot : public Pilot {
 public:
  explicit DetectingPilot(const PilotContext& ctx) : inner_(ctx) {
    tf_ = tag36h11_create();
    td_ = apriltag_detector_create();
    apriltag_detector_add_family(td_, tf_);
    td_->quad_decimate = 2.0;
    td_->nthreads = 1;
  }
  ~DetectingPilot() override {
    apriltag_detector_destroy(td_);
    tag36h11_destroy(tf_);
  }
  deckland::Setpoint step(const SensorFrame& in) override {
    for (const CameraFrame& f : in.images) {
      image_u8_t im{f.image.width, f.image.height, f.image.width, const_cast<uint8_t*>(f.image.data.data())};
      zarray_t* d = apriltag_detector_detect(td_, &im);
      detections += zarray_size(d);
      apriltag_detections_destroy(d);
    }
    return inner_.step(in);
  }
  std::string stateName() const override { return inner_.stateName(); }
  int aborts() const override { return 0; }
  static inline long detections = 0;

 private:
  ScriptedPilot inner_;
  apriltag_family_t* tf_;
  apriltag_detector_t* td_;
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"real-time factor of the simulator"};
  std::string scenario;
  int seeds = 3;
  app.add_option("--scenario", scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  app.add_option("--seeds", seeds, "seeds 1..N");
  CLI11_PARSE(app, argc, argv);
  const Scenario base = loadScenario(scenario);
  struct Mode {
    const char* name;
    bool render, detect;
    double sim = 0, wall = 0, cpu = 0;
    long frames = 0;
  } modes[] = {{"no-render", false, false}, {"render", true, false}, {"render+det", true, true}};
  for (int s = 1; s <= seeds; ++s)
    for (Mode& m : modes) {
      Scenario sc = base;
      sc.seed = s;
      sc.render = m.render;
      RunOptions ro;  // no files: the outputs are not timed
      const PilotFactory f = m.detect ? PilotFactory([](const PilotContext& c) { return std::make_unique<DetectingPilot>(c); })
                                      : scriptedPilotFactory();
      const std::clock_t c0 = std::clock();
      const Outcome o = runLanding(sc, f, ro);
      m.cpu += double(std::clock() - c0) / CLOCKS_PER_SEC;
      m.sim += o.sim_time_s;
      m.wall += o.wall_time_s;
      m.frames += o.frames_rendered;
    }
  std::printf("scenario %s, %d seeds, camera %.0f Hz, physics %.0f Hz, control %.0f Hz\n", scenario.c_str(),
              seeds, base.camera_sim.rate_hz, base.physics_rate_hz, base.control_rate_hz);
  std::printf("%-11s %9s %9s %9s %11s %11s %9s %14s\n", "mode", "sim [s]", "wall [s]", "cpu [s]",
              "RT x wall", "RT x cpu", "vs base", "cpu ms/frame");
  for (const Mode& m : modes) {
    char per_frame[32] = "-";
    if (m.frames) std::snprintf(per_frame, sizeof per_frame, "%.2f", (m.cpu - modes[0].cpu * m.sim / modes[0].sim) / m.frames * 1e3);
    std::printf("%-11s %9.1f %9.2f %9.2f %11.1f %11.1f %9.2f %14s\n", m.name, m.sim, m.wall, m.cpu,
                m.sim / m.wall, m.sim / m.cpu, (m.sim / m.wall) / (modes[0].sim / modes[0].wall), per_frame);
  }
  std::printf("(detections: %ld)\n", DetectingPilot::detections);
  return 0;
}
