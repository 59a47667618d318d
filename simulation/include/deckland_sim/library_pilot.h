#pragma once
/// \file
/// \brief The library's landing system as the simulator's pilot: deckland::LandingPipeline fed
/// with exactly what the simulated sensors deliver (images, ranges, state estimates, the vessel's
/// GPS), as the ROS nodes are fed on the robot. No ground truth goes in.

#include <memory>
#include <string>

#include "deckland/landing_pipeline.h"
#include "deckland_sim/pilot.h"

namespace deckland::sim {

/// deckland's pilot. Reads the scenario's pad, camera and mission, and the given landing and
/// perception config files ("" for the built-in defaults).
class LibraryPilot : public Pilot {
 public:
  LibraryPilot(const PilotContext& ctx, const std::string& landing_config,
               const std::string& perception_config);
  Setpoint step(const SensorFrame& in) override;
  std::string stateName() const override { return state_; }
  int aborts() const override { return aborts_; }
  std::vector<std::string> transitions() const override;
  const LandingPipeline& pipeline() const { return *pipeline_; }

 private:
  std::unique_ptr<LandingPipeline> pipeline_;
  Setpoint last_;
  bool have_setpoint_ = false;
  std::string state_ = "initialization";
  int aborts_ = 0;
  double last_gps_stamp_s_ = -1.0;
};

/// A PilotFactory making LibraryPilot with these config files ("" for the defaults).
PilotFactory libraryPilotFactory(const std::string& landing_config = "",
                                 const std::string& perception_config = "");

}  // namespace deckland::sim
