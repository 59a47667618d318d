#pragma once
/// \file
/// \brief The bodies of deckland's fuzz targets, shared by the libFuzzer programs of fuzz/ and by
/// test/FuzzRegressionTest.cpp, which feeds every saved input through the normal build.
///
/// Each function takes one input (the bytes libFuzzer generates, or a file of a corpus) and
/// returns normally when deckland behaved: the input was either accepted, and the result holds
/// the documented invariants, or refused with a deckland::InputError naming the file. Anything
/// else (another exception, a broken invariant, a sanitizer report) is a bug: the function prints
/// what went wrong and aborts, which libFuzzer records as a crash.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace deckland::fuzz {

/// parsePadLayout() (pad.yaml).
void padLayout(const std::uint8_t* data, std::size_t size);
/// parseCameraModel() (ROS camera_calibration YAML), then project/undistort at a few pixels.
void cameraModel(const std::uint8_t* data, std::size_t size);
/// deckland::sim::parseScenario() (scenario YAML; relative paths resolve against config/scenarios).
void scenario(const std::uint8_t* data, std::size_t size);
/// parseMission(), then a few steps of the MissionSequencer on what it accepted.
void mission(const std::uint8_t* data, std::size_t size);
/// parseLandingConfig() (config/landing.yaml).
void landingConfig(const std::uint8_t* data, std::size_t size);
/// parsePerceptionConfig() (config/perception.yaml).
void perceptionConfig(const std::uint8_t* data, std::size_t size);
/// PadEstimator::estimate() on detections decoded from the bytes (config/pad.yaml and
/// config/camera.yaml): ids of the layout or not, corner sets near a true projection or arbitrary
/// doubles (NaN, Inf, huge), sizes, areas, per-tag poses, ambiguity flags, a previous estimate.
void padEstimator(const std::uint8_t* data, std::size_t size);

/// One fuzz target: its name (the folder of its corpus) and its body.
struct Target {
  const char* name;
  void (*run)(const std::uint8_t*, std::size_t);
};
/// Every target above, in a fixed order.
const std::vector<Target>& targets();

}  // namespace deckland::fuzz
