#include "deckland/estimation/deck_predictor.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "config/config_checks.h"
#include "config/landing_tables.h"
#include "deckland/input_error.h"

namespace deckland {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kHorizonStep_s = 0.5;
}  // namespace

std::string toString(DeckAxis axis) {
  switch (axis) {
    case DeckAxis::kHeave:
      return "heave";
    case DeckAxis::kRoll:
      return "roll";
    case DeckAxis::kPitch:
      return "pitch";
  }
  return "unknown";
}

std::string toString(DeckModel model) {
  switch (model) {
    case DeckModel::kHarmonic:
      return "harmonic";
    case DeckModel::kResonator:
      return "resonator";
  }
  return "unknown";
}

void DeckPredictorConfig::validate() const { detail::checkRanges(*this); }

// --- one channel (the models: deck_predictor_harmonic.cpp, deck_predictor_resonator.cpp) ---------

DeckChannel::DeckChannel(const DeckPredictorConfig& config, double max_abs_value, DeckModel kind)
    : config_(config), max_abs_value_(max_abs_value), kind_(kind) {
  for (double h = kHorizonStep_s; h <= config_.max_horizon_s + 1e-9; h += kHorizonStep_s) {
    horizons_s_.push_back(h);
  }
  reset();
}

void DeckChannel::reset() {
  bins_.clear();
  open_ = false;
  current_ = Bin{0.0, 0.0, 0};
  last_stamp_s_ = -std::numeric_limits<double>::infinity();
  last_fit_s_ = -std::numeric_limits<double>::infinity();
  model_ = HarmonicModel{};
  resonator_ = ResonatorModel{};
  refits_since_search_ = 0;
  pending_.clear();
  scored_ms_.assign(horizons_s_.size(), 0.0);
  scored_n_.assign(horizons_s_.size(), 0);
}

bool DeckChannel::add(double stamp_s, double value) {
  if (!std::isfinite(stamp_s) || !std::isfinite(value) || std::abs(value) > max_abs_value_) {
    return false;
  }
  if (stamp_s < last_stamp_s_) return false;
  if (stamp_s - last_stamp_s_ > config_.max_gap_s && std::isfinite(last_stamp_s_)) reset();
  last_stamp_s_ = stamp_s;
  const double dt = config_.sample_period_s;
  const double bin_t = (std::floor(stamp_s / dt) + 0.5) * dt;
  if (open_ && std::abs(bin_t - current_.t_s) < 0.25 * dt) {
    current_.sum += value;
    current_.sum_sq += value * value;
    ++current_.n;
    return true;
  }
  if (open_) closeBin();
  current_ = Bin{bin_t, value, 1, value * value};
  open_ = true;
  return true;
}

void DeckChannel::closeBin() {
  const Bin bin = current_;
  open_ = false;
  bins_.push_back(bin);
  while (!bins_.empty() && bins_.front().t_s < bin.t_s - config_.window_s) bins_.pop_front();
  score(bin.t_s, bin.value());
  if (bin.t_s - last_fit_s_ >= config_.refit_period_s - 1e-9 &&
      bins_.back().t_s - bins_.front().t_s >= config_.min_window_s) {
    if (kind_ == DeckModel::kResonator) {
      refitResonator();
    } else {
      refit();
    }
    last_fit_s_ = bin.t_s;
  } else if (kind_ == DeckModel::kResonator) {
    updateResonator(bin);  // every bin filtered, not only at a refit
  }
}

void DeckChannel::score(double t_s, double value) {
  const double half = 0.5 * config_.sample_period_s + 1e-9;
  const double alpha_floor = std::min(1.0, config_.refit_period_s / config_.error_tau_s);
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->target_s < t_s - half) {  // its bin was missed (a gap): drop it
      it = pending_.erase(it);
    } else if (std::abs(it->target_s - t_s) <= half) {
      const std::size_t j = it->horizon_index;
      const double e = it->value - value;
      ++scored_n_[j];
      const double alpha = std::max(1.0 / scored_n_[j], alpha_floor);
      scored_ms_[j] += alpha * (e * e - scored_ms_[j]);
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
}

void DeckChannel::pushPending() {
  const double t_ref = bins_.back().t_s;
  for (std::size_t j = 0; j < horizons_s_.size(); ++j) {
    const double target = t_ref + horizons_s_[j];
    pending_.push_back({target, modelValue(target), j});
  }
}

std::size_t DeckChannel::horizonIndex(double horizon_s) const {
  const double k = std::ceil(std::max(horizon_s, kHorizonStep_s) / kHorizonStep_s - 1e-9) - 1.0;
  return std::min(static_cast<std::size_t>(std::max(k, 0.0)), horizons_s_.size() - 1);
}

double DeckChannel::scoredRms(double horizon_s) const {
  if (!std::isfinite(horizon_s)) return kNaN;
  const double h = std::clamp(horizon_s, kHorizonStep_s, horizons_s_.back());
  const std::size_t hi = horizonIndex(h);
  const std::size_t lo = hi > 0 && horizons_s_[hi] > h + 1e-9 ? hi - 1 : hi;
  if (scored_n_[hi] == 0 || scored_n_[lo] == 0) return kNaN;
  const double u = hi == lo ? 0.0 : (h - horizons_s_[lo]) / (horizons_s_[hi] - horizons_s_[lo]);
  return std::sqrt((1.0 - u) * scored_ms_[lo] + u * scored_ms_[hi]);
}

int DeckChannel::checks(double horizon_s) const {
  if (!std::isfinite(horizon_s)) return 0;
  return scored_n_[horizonIndex(std::min(horizon_s, horizons_s_.back()))];
}

bool DeckChannel::modelValid() const {
  switch (kind_) {
    case DeckModel::kResonator:
      return resonator_.valid;
    case DeckModel::kHarmonic:
      break;
  }
  return model_.valid;
}

double DeckChannel::modelValue(double t_s) const {
  switch (kind_) {
    case DeckModel::kResonator:
      return resonator_.value(t_s);
    case DeckModel::kHarmonic:
      break;
  }
  return model_.value(t_s);
}

double DeckChannel::modelRate(double t_s) const {
  switch (kind_) {
    case DeckModel::kResonator:
      return resonator_.rate(t_s);
    case DeckModel::kHarmonic:
      break;
  }
  return model_.rate(t_s);
}

double DeckChannel::signalRms() const {
  switch (kind_) {
    case DeckModel::kResonator:
      return resonator_.signal_rms;
    case DeckModel::kHarmonic:
      break;
  }
  return model_.signal_rms;
}

double DeckChannel::residualRms() const {
  switch (kind_) {
    case DeckModel::kResonator:
      return resonator_.residual_rms;
    case DeckModel::kHarmonic:
      break;
  }
  return model_.residual_rms;
}

bool DeckChannel::confident(double horizon_s) const {
  if (!modelValid() || !std::isfinite(horizon_s) || horizon_s > config_.max_horizon_s) return false;
  if (checks(horizon_s) < config_.min_checks) return false;
  const double rms = scoredRms(horizon_s);
  return std::isfinite(rms) && rms <= config_.max_error_ratio * signalRms();
}

DeckPrediction DeckChannel::predict(double t_s) const {
  DeckPrediction p;
  p.t_s = t_s;
  p.horizon_s = t_s - last_stamp_s_;
  const double t_ref = kind_ == DeckModel::kResonator ? resonator_.t_ref_s : model_.t_ref_s;
  if (!modelValid() || !std::isfinite(t_s) || p.horizon_s > config_.max_horizon_s ||
      t_s < t_ref - config_.window_s) {
    return p;
  }
  p.valid = true;
  p.value = modelValue(t_s);
  p.rate = modelRate(t_s);
  const double scored = scoredRms(std::max(p.horizon_s, 0.0));
  if (kind_ == DeckModel::kResonator) {
    // The filter's own 1-sigma (the innovations' RMS is not a floor: it holds the measurement
    // noise, which the filtered state does not), the scored error where larger.
    const double own = resonator_.stddev(t_s);
    p.std = std::isfinite(scored) ? std::max(scored, own) : own;
    return p;
  }
  const double residual = residualRms();
  p.std = std::isfinite(scored) ? std::max(scored, residual) : std::max(signalRms(), residual);
  return p;
}

// --- three channels ------------------------------------------------------------------------------

namespace {
const DeckPredictorConfig& validated(const DeckPredictorConfig& c) {
  c.validate();
  return c;
}
}  // namespace

DeckPredictor::DeckPredictor(const DeckPredictorConfig& config)
    : config_(validated(config)),
      channels_{DeckChannel(config_, config_.max_abs_heave_m, DeckModel::kHarmonic),
                DeckChannel(config_, config_.max_abs_tilt_rad, DeckModel::kResonator),
                DeckChannel(config_, config_.max_abs_tilt_rad, DeckModel::kResonator)} {}

bool DeckPredictor::addHeave(double stamp_s, double deck_z_w_m) {
  return channels_[0].add(stamp_s, deck_z_w_m);
}

bool DeckPredictor::addTilt(double stamp_s, double roll_rad, double pitch_rad) {
  if (!std::isfinite(stamp_s) || !std::isfinite(roll_rad) || !std::isfinite(pitch_rad) ||
      std::abs(roll_rad) > config_.max_abs_tilt_rad ||
      std::abs(pitch_rad) > config_.max_abs_tilt_rad || stamp_s < channels_[1].lastStamp() ||
      stamp_s < channels_[2].lastStamp()) {
    return false;
  }
  return channels_[1].add(stamp_s, roll_rad) && channels_[2].add(stamp_s, pitch_rad);
}

DeckPrediction DeckPredictor::predict(DeckAxis axis, double t_s) const {
  return channel(axis).predict(t_s);
}

bool DeckPredictor::confident(DeckAxis axis, double horizon_s) const {
  return channel(axis).confident(horizon_s);
}

void DeckPredictor::reset() {
  for (DeckChannel& c : channels_) c.reset();
}

}  // namespace deckland
