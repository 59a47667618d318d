// sim_realtime_bench: real-time factor of deckland_sim's closed loop on this machine.
//
//   sim_realtime_bench --scenario S.yaml [--seeds N]
//
// For each of N seeds it runs the same scenario three ways, in this process, one after the other:
//   physics    no camera (physics, rangefinder, state estimate, the library's pilot): the baseline,
//              "without rendering"
//   render     camera frames rendered (OSMesa, 640x480 at the scenario's rate) and delivered to the
//              ScriptedPilot placeholder, which ignores them: the cost of rendering alone
//   deckland   rendered and flown by the library's pilot (LibraryPilot: AprilTag detection,
//              pose, fusion, range filter, guidance on every frame): the closed loop as campaigns
//              and the ROS demo run it
// and prints the real-time factor of each (simulated time over wall time, and over this process's
// CPU time, which a shared, loaded machine disturbs less), its ratio to the baseline, and the CPU
// time per rendered frame beyond the baseline's cost per simulated second.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <ctime>

#include "deckland_sim/library_pilot.h"
#include "deckland_sim/run.h"
#include "deckland_sim/scenario.h"

using namespace deckland::sim;

int main(int argc, char** argv) {
  CLI::App app{"real-time factor of the simulator"};
  std::string scenario;
  int seeds = 3;
  app.add_option("--scenario", scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  app.add_option("--seeds", seeds, "seeds 1..N")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  const Scenario base = loadScenario(scenario);
  struct Mode {
    const char* name;
    bool render;
    PilotFactory pilot;
    double sim = 0, wall = 0, cpu = 0;
    long frames = 0;
    int landed = 0;
  } modes[] = {{"physics", false, libraryPilotFactory()},
               {"render", true, scriptedPilotFactory()},
               {"deckland", true, libraryPilotFactory()}};
  for (int s = 1; s <= seeds; ++s)
    for (Mode& m : modes) {
      Scenario sc = base;
      sc.seed = s;
      sc.render = m.render;
      RunOptions ro;  // no files: the outputs are not timed
      const std::clock_t c0 = std::clock();
      const Outcome o = runLanding(sc, m.pilot, ro);
      m.cpu += double(std::clock() - c0) / CLOCKS_PER_SEC;
      m.sim += o.sim_time_s;
      m.wall += o.wall_time_s;
      m.frames += o.frames_rendered;
      m.landed += o.landed ? 1 : 0;
    }
  std::printf("scenario %s, seeds 1-%d, camera %.0f Hz, physics %.0f Hz, control %.0f Hz\n",
              scenario.c_str(), seeds, base.camera_sim.rate_hz, base.physics_rate_hz,
              base.control_rate_hz);
  std::printf("%-9s %7s %9s %9s %9s %10s %10s %8s %13s\n", "mode", "landed", "sim [s]", "wall [s]",
              "cpu [s]", "RT x wall", "RT x cpu", "vs base", "cpu ms/frame");
  const Mode& b = modes[0];
  for (const Mode& m : modes) {
    char per_frame[32] = "-";
    if (m.frames)
      std::snprintf(per_frame, sizeof per_frame, "%.2f",
                    (m.cpu - b.cpu / b.sim * m.sim) / m.frames * 1e3);
    std::printf("%-9s %4d/%-2d %9.1f %9.2f %9.2f %10.1f %10.1f %8.3f %13s\n", m.name, m.landed,
                seeds, m.sim, m.wall, m.cpu, m.sim / m.wall, m.sim / m.cpu,
                (m.sim / m.wall) / (b.sim / b.wall), per_frame);
  }
  return 0;
}
