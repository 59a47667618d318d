#pragma once
// Helpers of the simulator's tests: a temporary config folder (pad, camera, a mission written by
// the test: config/land.mission belongs to the mission component), scenarios from text.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "deckland_sim/scenario.h"

namespace deckland::sim::test {

inline std::string writeFile(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
  return path;
}

/// A fresh temporary folder of this process (tests run in parallel processes under ctest).
inline std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("deckland_simtest_" + std::to_string(getpid()) + "_" + name))
      .string();
}

/// A fresh folder holding config/{pad.yaml, camera.yaml, land.mission, scenarios/*.yaml}.
inline std::string makeConfigDir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path root = tempPath(name);
  fs::remove_all(root);
  const fs::path cfg = root / "config";
  fs::create_directories(cfg / "scenarios");
  const fs::path src = fs::path(DECKLAND_SOURCE_DIR) / "config";
  fs::copy_file(src / "pad.yaml", cfg / "pad.yaml");
  fs::copy_file(src / "camera.yaml", cfg / "camera.yaml");
  for (const auto& e : fs::directory_iterator(src / "scenarios"))
    fs::copy_file(e.path(), cfg / "scenarios" / e.path().filename());
  writeFile((cfg / "land.mission").string(),
            "takeoff 3.0\nclimb 5.0\ncruise 10 -4 5 1.5\ndescend 3.0\nland 0 0\n");
  return cfg.string();
}

/// A scenario from YAML text, with the defaults taken from `config_dir`.
inline Scenario scenarioFromText(const std::string& text, const std::string& config_dir) {
  return parseScenario(text, config_dir, "<test>", config_dir);
}

/// A scenario on a still sea (no heave, roll or pitch) plus the YAML of `extra`, with the
/// defaults taken from `config_dir`.
inline Scenario calmScenario(const std::string& config_dir, const std::string& extra = "") {
  return scenarioFromText(
      "sea: {heave_peak_to_peak_m: 0.0, roll_amplitude_deg: 0.0, pitch_amplitude_deg: 0.0}\n" +
          extra,
      config_dir);
}

}  // namespace deckland::sim::test
