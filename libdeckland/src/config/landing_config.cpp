#include "deckland/guidance/params.h"

#include <cmath>
#include <sstream>

#include "deckland/config/yaml_fields.h"
#include "config/config_checks.h"
#include "config/landing_tables.h"
#include "deckland/input_error.h"

namespace deckland {

namespace {
void check(bool ok, const std::string& section, const char* field, const std::string& expected) {
  detail::requireField(ok, section, field, expected);
}
}  // namespace

std::string toString(HorizontalLaw law) {
  switch (law) {
    case HorizontalLaw::kPi:
      return "pi";
    case HorizontalLaw::kPbvs:
      return "pbvs";
  }
  return "unknown";
}

std::string toString(TouchdownTiming timing) {
  switch (timing) {
    case TouchdownTiming::kImmediate:
      return "immediate";
    case TouchdownTiming::kCalmWindow:
      return "calm_window";
  }
  return "unknown";
}

std::string toString(TouchdownConfirmation confirmation) {
  switch (confirmation) {
    case TouchdownConfirmation::kRange:
      return "range";
    case TouchdownConfirmation::kMultiSensor:
      return "multi_sensor";
    case TouchdownConfirmation::kAuto:
      return "auto";
  }
  return "unknown";
}

void CalmWindowParams::validate() const { detail::checkRanges(*this); }

void HorizontalPiParams::validate() const { detail::checkRanges(*this); }

void GustFeedForwardParams::validate() const { detail::checkRanges(*this); }

void PbvsParams::validate() const { detail::checkRanges(*this); }

void VerticalParams::validate() const { detail::checkRanges(*this); }

void InspectionParams::validate() const { detail::checkRanges(*this); }

void HeightCheckParams::validate() const { detail::checkRanges(*this); }

void StateMachineParams::validate() const {
  detail::checkRanges(*this);
  check(!reacquire_climb || compensation_pad_timeout_s > pad_timeout_s, "landing",
        "reacquire_climb",
        "false unless compensation_pad_timeout_s is above pad_timeout_s (the climb to see the pad "
        "again would abort at once)");
}

void MissionParams::validate() const { detail::checkRanges(*this); }

void LandingConfig::validate() const {
  range_filter.validate();
  horizontal.validate();
  gust_ff.validate();
  pbvs.validate();
  vertical.validate();
  inspection.validate();
  landing.validate();
  mission.validate();
  deck_predictor.validate();
  calm_window.validate();
  touchdown.validate();
  latency.validate();
  state_estimate.validate();
  pad_motion.validate();
  height_check.validate();
  const double furthest_s =
      (landing.landing_height_m - landing.cut_height_m) / calm_window.final_speed_mps +
      calm_window.search_s + calm_window.refine_s;
  check(
      calm_window.wait_height_m == 0.0 || (calm_window.wait_height_m > landing.cut_height_m &&
                                           calm_window.wait_height_m < landing.landing_height_m),
      "calm_window", "wait_height_m",
      "0 (off) or a value between landing.cut_height_m and landing.landing_height_m (its "
      "default is " +
          [] {
            std::ostringstream s;
            s << CalmWindowParams{}.wait_height_m;
            return s.str();
          }() +
          " m: a landing_height_m at or below it needs wait_height_m lower, or 0)");
  // A press started by a false spike (a gust) flies at press_speed_mps onto the deck.
  check(touchdown.press_speed_mps <= landing.max_touchdown_speed_mps, "touchdown",
        "press_speed_mps", "0 (off) or a value up to landing.max_touchdown_speed_mps");
  check(landing.touchdown_timing != TouchdownTiming::kCalmWindow ||
            furthest_s <= deck_predictor.max_horizon_s,
        "calm_window", "search_s",
        "(landing_height_m - cut_height_m) / final_speed_mps + search_s + refine_s within "
        "deck_predictor.max_horizon_s");
}

namespace {

LandingConfig readLanding(const YAML::Node& root, const std::string& file) {
  LandingConfig c;
  detail::FieldReader top(root, file, "");
  detail::readLandingSections(top, c);
  top.finish();
  try {
    c.validate();
  } catch (const InputError& e) {
    throw InputError(file, detail::lineOf(root), e.field(), e.message());
  }
  return c;
}

}  // namespace

LandingConfig loadLandingConfig(const std::string& path) {
  return readLanding(detail::loadYamlFile(path), path);
}

LandingConfig parseLandingConfig(const std::string& yaml_text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "not valid YAML: " + e.msg);
  }
  return readLanding(root, name);
}

DeckEstimatorConfig deckEstimatorConfig(const LandingConfig& config) {
  const StateMachineParams& p = config.landing;
  DeckEstimatorConfig c;
  c.approx_deck_height_m = p.approx_deck_height_m;
  c.deck_height_tau_s = p.deck_height_tau_s;
  c.pad_timeout_s = p.pad_timeout_s;
  c.landing_pad_timeout_s = p.landing_pad_timeout_s;
  c.over_pad_m = p.align_exit_m;
  c.range_timeout_s = p.range_timeout_s;
  c.range_stale_timeout_s = config.range_filter.stale_timeout_s;
  c.lift_off_height_m = config.touchdown.range_agree_m;
  c.predictor = config.deck_predictor;
  c.pad_motion = config.pad_motion;
  return c;
}

}  // namespace deckland
