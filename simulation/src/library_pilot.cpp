#include "deckland_sim/library_pilot.h"
#include <cstdio>

#include "deckland/guidance/mission.h"
#include "deckland/guidance/params.h"
#include "deckland_sim/scenario.h"

#include <yaml-cpp/yaml.h>

namespace deckland::sim {

namespace {
// The landing config file (defaults when "") with the scenario's `landing_config:` keys set
// over it.
LandingConfig landingConfigFor(const std::string& file, const std::string& overrides) {
  if (overrides.empty()) return file.empty() ? LandingConfig{} : loadLandingConfig(file);
  YAML::Node base = file.empty() ? YAML::Node(YAML::NodeType::Map) : YAML::LoadFile(file);
  if (base.IsNull()) base = YAML::Node(YAML::NodeType::Map);
  for (const auto& section : YAML::Load(overrides)) {
    YAML::Node into = base[section.first.as<std::string>()];
    for (const auto& key : section.second) into[key.first.as<std::string>()] = key.second;
  }
  return parseLandingConfig(YAML::Dump(base), file + " with the scenario's landing keys");
}
}  // namespace

LibraryPilot::LibraryPilot(const PilotContext& ctx, const std::string& landing_config,
                           const std::string& perception_config) {
  LandingPipelineConfig config;
  config.landing = landingConfigFor(landing_config, ctx.scenario->landing_overrides);
  if (!perception_config.empty()) config.perception = loadPerceptionConfig(perception_config);
  config.bMc = ctx.bMc;
  pipeline_ = std::make_unique<LandingPipeline>(ctx.pad, ctx.camera,
                                                loadMission(ctx.scenario->mission), config);
}

Setpoint LibraryPilot::step(const SensorFrame& in) {
  pipeline_->addVehicleState(in.state);
  for (const RangeReading& r : in.ranges) pipeline_->addRange(r.stamp_s, r.range_m);
  for (const ImuSample& s : in.imu) pipeline_->addImu(s.stamp_s, s.specific_force_b);
  for (const ThrustSample& s : in.thrust) pipeline_->addThrust(s.stamp_s, s.thrust_ratio);
  for (const CameraFrame& f : in.images) {
    pipeline_->addImage(f.image.view(), f.stamp_s);
  }
  if (in.announced_pad && in.announced_pad->stamp_s > last_gps_stamp_s_) {
    pipeline_->setApproximatePad(in.announced_pad->position_w);
    last_gps_stamp_s_ = in.announced_pad->stamp_s;
  }
  if (const auto out = pipeline_->step(in.t_s)) {
    last_ = out->setpoint;
    have_setpoint_ = true;
    state_ = out->phase;
    if (out->landing) aborts_ = out->guidance.aborts;
  } else if (!have_setpoint_) {
    // No state estimate yet: hold where the vehicle is said to be (the autopilot's own hold).
    last_.stamp_s = in.t_s;
    last_.position_w = in.state.position_w;
  }
  return last_;
}

PilotFactory libraryPilotFactory(const std::string& landing_config,
                                 const std::string& perception_config) {
  return [landing_config, perception_config](const PilotContext& ctx) -> std::unique_ptr<Pilot> {
    return std::make_unique<LibraryPilot>(ctx, landing_config, perception_config);
  };
}

std::vector<std::string> LibraryPilot::transitions() const {
  std::vector<std::string> out;
  // Transitions and events in the order they happened; an event is written as a line of its
  // state to itself ("<t> s: <state> -> <state>: <text>"), which campaigns.py and
  // search_table.py read.
  const LandingStateMachine& landing = pipeline_->sequencer().landing();
  for (const RecordEntry& e : landing.record()) {
    char stamp[32];
    if (e.event) {
      const Event& ev = landing.events()[e.index];
      std::snprintf(stamp, sizeof stamp, "%.2f s: ", ev.stamp_s);
      out.push_back(stamp + std::string(toString(ev.state)) + " -> " + toString(ev.state) + ": " +
                    ev.text);
      continue;
    }
    const Transition& t = landing.log()[e.index];
    std::snprintf(stamp, sizeof stamp, "%.2f s: ", t.stamp_s);
    out.push_back(stamp + std::string(toString(t.from)) + " -> " + toString(t.to) + ": " +
                  t.reason);
  }
  return out;
}

}  // namespace deckland::sim
