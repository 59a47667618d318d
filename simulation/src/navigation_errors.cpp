#include "deckland_sim/navigation_errors.h"

#include <cmath>

namespace deckland::sim {

void SmoothDrift::advance(double t_s, std::mt19937_64& rng, std::normal_distribution<double>& n01) {
  auto vec = [&](double s) { return Eigen::Vector3d(s * n01(rng), s * n01(rng), s * n01(rng)); };
  const double sigma_drive = std::sqrt(2.0) * sigma_;
  if (last_t_ < 0) {
    drive_ = vec(sigma_drive);
    // stationary start: cov(drive, drift) = sigma_drive^2 / 2
    drift_ = 0.5 * drive_ + vec(0.5 * sigma_drive);
  } else {
    const double a = std::exp(-(t_s - last_t_) / tau_s_);
    drive_ = a * drive_ + vec(sigma_drive * std::sqrt(1 - a * a));
    drift_ = a * drift_ + (1 - a) * drive_;
  }
  last_t_ = t_s;
}

GpsGlitches::GpsGlitches(const GlitchConfig& cfg, std::mt19937_64& rng) : cfg_(cfg) {
  if (cfg_.rate_per_min > 0) drawNext(0.0, rng);
}

void GpsGlitches::drawNext(double from_s, std::mt19937_64& rng) {
  std::exponential_distribution<double> wait(cfg_.rate_per_min / 60.0);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI);
  onset_s_ = from_s + wait(rng);
  const double h = heading(rng);
  step_ = cfg_.step_m * Eigen::Vector3d(std::cos(h), std::sin(h), 0.0);
}

void GpsGlitches::advance(double t_s, std::mt19937_64& rng) {
  offset_.setZero();
  rate_.setZero();
  if (!(cfg_.rate_per_min > 0)) return;
  const double length_s = cfg_.absorb_s + cfg_.recover_s;
  // Glitches that ended before t_s (however long the step): the next onset after each.
  while (t_s >= onset_s_ + length_s) {
    if (!active_) ++count_;
    active_ = false;
    drawNext(onset_s_ + length_s, rng);
  }
  if (t_s < onset_s_) return;
  if (!active_) {
    active_ = true;
    ++count_;
  }
  // Raised cosines: 0 -> step over absorb_s, then step -> 0 over recover_s.
  const double tau = t_s - onset_s_;
  if (tau < cfg_.absorb_s) {
    const double x = M_PI * tau / cfg_.absorb_s;
    offset_ = step_ * 0.5 * (1 - std::cos(x));
    rate_ = step_ * 0.5 * std::sin(x) * M_PI / cfg_.absorb_s;
  } else {
    const double x = M_PI * (tau - cfg_.absorb_s) / cfg_.recover_s;
    offset_ = step_ * 0.5 * (1 + std::cos(x));
    rate_ = -step_ * 0.5 * std::sin(x) * M_PI / cfg_.recover_s;
  }
}

}  // namespace deckland::sim
