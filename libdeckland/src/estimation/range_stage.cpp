#include "deckland/estimation/range_stage.h"

namespace deckland {

RangeStage::RangeStage(const LandingConfig& config, double state_history_s)
    : filter_(config.range_filter, config.latency),
      track_(config.state_estimate, state_history_s) {}

RangeReject RangeStage::addRange(double capture_stamp_s, double range_m) {
  const auto state = track_.covers(capture_stamp_s) ? track_.at(capture_stamp_s) : std::nullopt;
  return filter_.update(capture_stamp_s, range_m, state ? &*state : nullptr);
}

}  // namespace deckland
