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

// --- the model -----------------------------------------------------------------------------------

double HarmonicModel::value(double t_s) const {
  const double tau = t_s - t_ref_s;
  double y = mean;
  for (std::size_t k = 0; k < omega_radps.size(); ++k) {
    y += a[k] * std::cos(omega_radps[k] * tau) + b[k] * std::sin(omega_radps[k] * tau);
  }
  return y;
}

double HarmonicModel::rate(double t_s) const {
  const double tau = t_s - t_ref_s;
  double r = 0.0;
  for (std::size_t k = 0; k < omega_radps.size(); ++k) {
    const double w = omega_radps[k];
    r += w * (-a[k] * std::sin(w * tau) + b[k] * std::cos(w * tau));
  }
  return r;
}

// --- one channel ---------------------------------------------------------------------------------

DeckChannel::DeckChannel(const DeckPredictorConfig& config, double max_abs_value,
                         DeckModel kind)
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

namespace {
// cos and sin of omega * tau_i at bins tau_i = -m_i dt (m_i decreasing with i, last m = 0), by
// rotation z_m = exp(-i omega m dt): no trigonometric call per bin.
void harmonicColumns(double omega, double dt, const std::vector<int>& m, double* c, double* s) {
  const std::complex<double> step = std::polar(1.0, -omega * dt);
  std::complex<double> z(1.0, 0.0);
  int at = 0;
  for (std::size_t ii = m.size(); ii-- > 0;) {
    while (at < m[ii]) {
      z *= step;
      ++at;
    }
    c[ii] = z.real();
    s[ii] = z.imag();
  }
}
}  // namespace

void DeckChannel::refit() {
  const std::size_t n = bins_.size();
  const double dt = config_.sample_period_s;
  const double t_ref = bins_.back().t_s;
  // Bin times are on the sample grid: tau_i = -m_i dt.
  std::vector<int> m(n);
  Eigen::VectorXd y(n), w(n);
  for (std::size_t i = 0; i < n; ++i) {
    m[i] = static_cast<int>(std::lround((t_ref - bins_[i].t_s) / dt));
    y[i] = bins_[i].value();
    w[i] = std::exp(-(t_ref - bins_[i].t_s) / config_.fit_weight_tau_s);
  }
  const double wsum = w.sum();
  const double mean0 = w.dot(y) / wsum;
  const double signal_ms = w.dot((y.array() - mean0).square().matrix()) / wsum;
  const double n_eff = wsum * wsum / w.squaredNorm();

  // The frequency grid: C(i, f) = cos(w_f tau_i), S(i, f) = sin(w_f tau_i), and the weighted
  // Gram entries of each (cos, sin) pair, which do not depend on the residual.
  const double f0 = config_.min_frequency_radps, df = config_.frequency_step_radps;
  const std::size_t nf =
      static_cast<std::size_t>(std::floor((config_.max_frequency_radps - f0) / df + 1e-9)) + 1;
  Eigen::MatrixXd C(n, nf), S(n, nf);
  for (std::size_t f = 0; f < nf; ++f) {
    harmonicColumns(f0 + df * f, dt, m, C.col(f).data(), S.col(f).data());
  }
  const Eigen::VectorXd cc = C.cwiseAbs2().transpose() * w;
  const Eigen::VectorXd ss = S.cwiseAbs2().transpose() * w;
  const Eigen::VectorXd cs = C.cwiseProduct(S).transpose() * w;

  const double span = bins_.back().t_s - bins_.front().t_s;
  const double min_sep = M_PI / std::max(span, 1.0);

  // theta = [mean, a_1, b_1, w_1, ..., a_K, b_K, w_K]; y = mean + sum a cos(w tau) + b sin(w tau).
  std::vector<double> col_c(n), col_s(n);
  auto residualOf = [&](const Eigen::VectorXd& th, Eigen::MatrixXd* J) {
    const std::size_t K = (th.size() - 1) / 3;
    Eigen::VectorXd r = y.array() - th[0];
    if (J) {
      J->resize(n, th.size());
      J->col(0).setOnes();
    }
    for (std::size_t k = 0; k < K; ++k) {
      const double a = th[1 + 3 * k], b = th[2 + 3 * k], om = th[3 + 3 * k];
      harmonicColumns(om, dt, m, col_c.data(), col_s.data());
      for (std::size_t i = 0; i < n; ++i) {
        r[i] -= a * col_c[i] + b * col_s[i];
        if (J) {
          (*J)(i, 1 + 3 * k) = col_c[i];
          (*J)(i, 2 + 3 * k) = col_s[i];
          (*J)(i, 3 + 3 * k) = -m[i] * dt * (-a * col_s[i] + b * col_c[i]);
        }
      }
    }
    return r;
  };
  auto costOf = [&](const Eigen::VectorXd& r) { return w.dot(r.cwiseAbs2()); };
  // Levenberg-Marquardt on the weighted squared residual over all of theta: the grid and the
  // leakage between neighbouring components bias the pursuit's frequencies, this removes it.
  auto refine = [&](Eigen::VectorXd& th) {
    const std::size_t K = (th.size() - 1) / 3;
    Eigen::MatrixXd J;
    Eigen::VectorXd r = residualOf(th, &J);
    double cost = costOf(r);
    double lambda = 1e-3;
    for (int it = 0; it < 6; ++it) {
      const Eigen::MatrixXd Jw = w.asDiagonal() * J;
      // Small products evaluated coefficient-wise: no GEMM (nor its OpenMP threads).
      const Eigen::MatrixXd H = J.transpose().lazyProduct(Jw);
      const Eigen::VectorXd g = Jw.transpose() * r;
      bool improved = false, converged = false;
      for (int tries = 0; tries < 4 && !improved; ++tries) {
        Eigen::MatrixXd Hl = H;
        Hl.diagonal() += lambda * H.diagonal().cwiseMax(1e-12);
        const Eigen::VectorXd delta = Hl.ldlt().solve(g);
        if (!delta.allFinite()) break;
        const Eigen::VectorXd cand = th + delta;
        bool ok = true;
        for (std::size_t k = 0; k < K; ++k) {
          const double om = cand[3 + 3 * k];
          ok = ok && om >= 0.5 * config_.min_frequency_radps &&
               om <= 1.5 * config_.max_frequency_radps;
          for (std::size_t j = k + 1; j < K; ++j) {
            ok = ok && std::abs(om - cand[3 + 3 * j]) >= 0.5 * min_sep;
          }
        }
        const double c_new = ok ? costOf(residualOf(cand, nullptr)) : cost;
        if (ok && c_new < cost) {
          converged = cost - c_new < 1e-6 * cost;
          th = cand;
          cost = c_new;
          lambda = std::max(lambda * 0.3, 1e-9);
          improved = true;
        } else {
          lambda *= 10.0;
        }
      }
      if (!improved || converged) break;
      r = residualOf(th, &J);
    }
  };

  // Matching pursuit: at each pass the grid frequency whose (cos, sin) pair removes the most of
  // the weighted residual (refined by a parabola), then the joint fit of every component so far.
  Eigen::VectorXd theta(1);
  theta[0] = mean0;
  Eigen::VectorXd residual = y.array() - mean0;
  for (int k = 0; k < config_.harmonics; ++k) {
    const Eigen::VectorXd wr = w.cwiseProduct(residual);
    const Eigen::VectorXd rc = C.transpose() * wr, rs = S.transpose() * wr;
    std::vector<double> e(nf, 0.0);
    std::size_t best = nf;
    for (std::size_t f = 0; f < nf; ++f) {
      const double omega = f0 + df * f;
      bool near = false;
      for (Eigen::Index j = 3; j < theta.size(); j += 3) {
        near = near || std::abs(theta[j] - omega) < min_sep;
      }
      if (near) continue;
      const double det = cc[f] * ss[f] - cs[f] * cs[f];
      if (!(det > 1e-12 * (cc[f] + ss[f]) * (cc[f] + ss[f]))) continue;
      // r^T N^-1 r with N = [cc cs; cs ss]: the weighted residual the pair removes.
      e[f] = (ss[f] * rc[f] * rc[f] - 2.0 * cs[f] * rc[f] * rs[f] + cc[f] * rs[f] * rs[f]) / det;
      if (best == nf || e[f] > e[best]) best = f;
    }
    if (best == nf || !(e[best] > 0.0)) break;
    double omega = f0 + df * best;
    if (best > 0 && best + 1 < nf && e[best - 1] > 0.0 && e[best + 1] > 0.0) {
      const double den = e[best - 1] - 2.0 * e[best] + e[best + 1];
      if (den < 0.0) omega += df * std::clamp(0.5 * (e[best - 1] - e[best + 1]) / den, -0.5, 0.5);
    }
    const double det = cc[best] * ss[best] - cs[best] * cs[best];
    Eigen::VectorXd cand(theta.size() + 3);
    cand.head(theta.size()) = theta;
    cand[theta.size()] = (ss[best] * rc[best] - cs[best] * rs[best]) / det;
    cand[theta.size() + 1] = (cc[best] * rs[best] - cs[best] * rc[best]) / det;
    cand[theta.size() + 2] = omega;
    refine(cand);
    const Eigen::VectorXd rk = residualOf(cand, nullptr);
    // Model order by the Bayesian information criterion on the weighted residual (n_eff the
    // effective sample count of the weights): a harmonic (3 parameters) that explains noise only
    // is not kept, it would extrapolate that noise.
    const double rss_before = costOf(residual), rss_after = costOf(rk);
    if (!cand.allFinite() || !(rss_after > 0.0) ||
        n_eff * std::log(rss_before / rss_after) < 3.0 * std::log(n_eff)) {
      break;
    }
    theta = cand;
    residual = rk;
  }
  const std::size_t K = (theta.size() - 1) / 3;
  if (K == 0) {
    model_ = HarmonicModel{};
    return;
  }
  HarmonicModel model;
  model.valid = true;
  model.t_ref_s = t_ref;
  model.mean = theta[0];
  for (std::size_t k = 0; k < K; ++k) {
    model.omega_radps.push_back(theta[3 + 3 * k]);
    model.a.push_back(theta[1 + 3 * k]);
    model.b.push_back(theta[2 + 3 * k]);
  }
  model.residual_rms = std::sqrt(w.dot(residual.cwiseAbs2()) / wsum);
  model.signal_rms = std::sqrt(signal_ms);
  model_ = model;
  pushPending();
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
  const double u =
      hi == lo ? 0.0 : (h - horizons_s_[lo]) / (horizons_s_[hi] - horizons_s_[lo]);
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

// --- the resonator model -------------------------------------------------------------------------

namespace {
// Up to 4 oscillators and the mean: fixed-capacity matrices, no allocation in the filter's loop.
using ResMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 9, 9>;
using ResVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 9, 1>;

// One oscillator's free decay over h: [y, y'](h) = [[a, b], [c, d]] [y, y'](0), for
// y'' + 2 zeta w y' + w^2 y = 0 (zeta < 1).
struct Decay {
  double a, b, c, d;
};
Decay decayOver(double w, double zeta, double h) {
  const double s = zeta * w, wd = w * std::sqrt(1.0 - zeta * zeta);
  const double e = std::exp(-s * h), co = std::cos(wd * h), si = std::sin(wd * h);
  return {e * (co + s / wd * si), e * si / wd, -e * w * w / wd * si, e * (co - s / wd * si)};
}

struct ResonatorParams {
  std::vector<double> w, zeta;
};

// The transition over h and the noise it drives, Q(h) = S - Phi S Phi^T with S the stationary
// covariance (each oscillator's y and y' uncorrelated, var y' = w^2 var y); the mean is constant.
void transition(const ResonatorParams& rp, const std::vector<double>& var, double h, ResMat* F,
                ResMat* Q) {
  const Eigen::Index n = static_cast<Eigen::Index>(2 * rp.w.size() + 1);
  F->setZero(n, n);
  Q->setZero(n, n);
  for (std::size_t k = 0; k < rp.w.size(); ++k) {
    const Eigen::Index i = static_cast<Eigen::Index>(2 * k);
    const Decay D = decayOver(rp.w[k], rp.zeta[k], h);
    (*F)(i, i) = D.a;
    (*F)(i, i + 1) = D.b;
    (*F)(i + 1, i) = D.c;
    (*F)(i + 1, i + 1) = D.d;
    const double sy = var[k], sv = var[k] * rp.w[k] * rp.w[k];
    (*Q)(i, i) = sy - (D.a * D.a * sy + D.b * D.b * sv);
    (*Q)(i, i + 1) = -(D.a * D.c * sy + D.b * D.d * sv);
    (*Q)(i + 1, i) = (*Q)(i, i + 1);
    (*Q)(i + 1, i + 1) = sv - (D.c * D.c * sy + D.d * D.d * sv);
  }
  (*F)(n - 1, n - 1) = 1.0;
}

struct FilterRun {
  ResVec x;
  ResMat P;
  double log_likelihood = -std::numeric_limits<double>::infinity();
  double innovation_ms = 0.0;
};

struct BinSample {
  double t_s, value;
  int n;
};

// One step of the filter: (x, P) propagated over `steps` transitions, then updated with a bin of
// n samples. The measurement is the sum of the oscillators and the mean, C = [1 0 1 0 ... 1], its
// noise variance noise_var / n. Returns the innovation and its variance (no update when S <= 0).
struct Innovation {
  double e = 0.0, S = 0.0;
};
Innovation filterBin(const ResMat& F, const ResMat& Q, long steps, double value, int n,
                     double noise_var, ResVec* x, ResMat* P) {
  const Eigen::Index dim = x->size();
  for (; steps > 0; --steps) {
    *x = F * *x;
    *P = F * *P * F.transpose() + Q;
  }
  // P C is the sum of P's columns 0, 2, ..., dim - 1.
  ResVec PC = P->col(dim - 1);
  double cx = (*x)[dim - 1];
  for (Eigen::Index i = 0; i + 1 < dim; i += 2) {
    PC += P->col(i);
    cx += (*x)[i];
  }
  Innovation in{value - cx, noise_var / n + PC[dim - 1]};
  for (Eigen::Index i = 0; i + 1 < dim; i += 2) in.S += PC[i];
  if (!(in.S > 0.0)) return in;
  *x += PC * (in.e / in.S);
  *P -= PC * PC.transpose() / in.S;
  *P = 0.5 * (*P + P->transpose());
  return in;
}

// The Kalman filter over the bins, from the stationary prior about `mean`.
FilterRun runFilter(const ResonatorParams& rp, const std::vector<double>& var, double mean,
                    double mean_var, double noise_var, const std::vector<BinSample>& bins,
                    double dt) {
  const Eigen::Index n = static_cast<Eigen::Index>(2 * rp.w.size() + 1);
  ResMat F, Q;
  transition(rp, var, dt, &F, &Q);
  FilterRun r;
  r.x.setZero(n);
  r.x[n - 1] = mean;
  r.P.setZero(n, n);
  for (std::size_t k = 0; k < rp.w.size(); ++k) {
    r.P(2 * k, 2 * k) = var[k];
    r.P(2 * k + 1, 2 * k + 1) = var[k] * rp.w[k] * rp.w[k];
  }
  r.P(n - 1, n - 1) = mean_var;
  r.log_likelihood = 0.0;
  double t = bins.empty() ? 0.0 : bins.front().t_s;
  for (const BinSample& b : bins) {
    const Innovation in =
        filterBin(F, Q, std::lround((b.t_s - t) / dt), b.value, b.n, noise_var, &r.x, &r.P);
    t = b.t_s;
    if (!(in.S > 0.0)) continue;
    r.log_likelihood -= 0.5 * (std::log(2.0 * M_PI * in.S) + in.e * in.e / in.S);
    r.innovation_ms += in.e * in.e;
  }
  if (!bins.empty()) r.innovation_ms /= static_cast<double>(bins.size());
  return r;
}
}  // namespace

double ResonatorModel::value(double t_s) const {
  if (!valid) return kNaN;
  const double h = t_s - t_ref_s;
  double y = state.back();
  for (std::size_t k = 0; k < omega_radps.size(); ++k) {
    const Decay D = decayOver(omega_radps[k], damping[k], h);
    y += D.a * state[2 * k] + D.b * state[2 * k + 1];
  }
  return y;
}

double ResonatorModel::rate(double t_s) const {
  if (!valid) return kNaN;
  const double h = t_s - t_ref_s;
  double r = 0.0;
  for (std::size_t k = 0; k < omega_radps.size(); ++k) {
    const Decay D = decayOver(omega_radps[k], damping[k], h);
    r += D.c * state[2 * k] + D.d * state[2 * k + 1];
  }
  return r;
}

double ResonatorModel::stddev(double t_s) const {
  if (!valid) return kNaN;
  const Eigen::Index n = static_cast<Eigen::Index>(state.size());
  ResMat F, Q;
  transition({omega_radps, damping}, variance, std::max(t_s - t_ref_s, 0.0), &F, &Q);
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> P(
      covariance.data(), n, n);
  ResVec c(n);
  for (Eigen::Index i = 0; i < n; ++i) c[i] = (i % 2 == 0) ? 1.0 : 0.0;
  c[n - 1] = 1.0;
  const ResVec fc = F.transpose() * c;
  const double v = fc.dot(P * fc) + c.dot(Q * c);
  return std::sqrt(std::max(v, 0.0));
}

void DeckChannel::refitResonator() {
  const double dt = config_.sample_period_s;
  std::vector<BinSample> bins;
  bins.reserve(bins_.size());
  double sum = 0.0, sum_sq = 0.0, spread = 0.0, inv_n = 0.0;
  int spread_dof = 0;
  for (const Bin& b : bins_) {
    const double v = b.value();
    bins.push_back({b.t_s, v, b.n});
    sum += v;
    sum_sq += v * v;
    inv_n += 1.0 / b.n;
    if (b.n >= 2) {
      spread += std::max(b.sum_sq - b.sum * b.sum / b.n, 0.0);
      spread_dof += b.n - 1;
    }
  }
  const double nb = static_cast<double>(bins.size());
  const double mean = sum / nb;
  const double bin_var = std::max(sum_sq / nb - mean * mean, 0.0);
  // The measurement noise from the samples' spread within their bins (the deck moves little in a
  // bin); without enough of it, a tenth of the signal's variance.
  const double noise_var = spread_dof >= 10 ? spread / spread_dof : 0.1 * bin_var * nb / inv_n;
  // What the oscillators share: the bins' variance less the noise left in a bin's mean.
  const double signal_var = std::max(bin_var - noise_var * inv_n / nb, 0.05 * bin_var);
  if (!(signal_var > 0.0)) {
    resonator_ = ResonatorModel{};
    return;
  }
  const double step = config_.resonator_frequency_step_radps;
  std::vector<double> grid;
  for (double w = config_.min_frequency_radps; w <= config_.max_frequency_radps + 1e-9; w += step) {
    grid.push_back(w);
  }
  std::vector<double> dampings{config_.resonator_min_damping};
  if (config_.resonator_max_damping > config_.resonator_min_damping) {
    dampings.push_back(std::sqrt(config_.resonator_min_damping * config_.resonator_max_damping));
    dampings.push_back(config_.resonator_max_damping);
  }
  auto evaluate = [&](const ResonatorParams& rp) {
    const std::vector<double> var(rp.w.size(), signal_var / static_cast<double>(rp.w.size()));
    return runFilter(rp, var, mean, bin_var + noise_var, noise_var, bins, dt);
  };
  ResonatorParams best;
  FilterRun best_run;
  // A local pass: each oscillator's frequency a grid step either way, and its damping; kept where
  // the likelihood rises.
  auto localPass = [&]() {
    for (std::size_t k = 0; k < best.w.size(); ++k) {
      for (double dw : {-step, step}) {
        ResonatorParams c = best;
        c.w[k] += dw;
        if (c.w[k] < config_.min_frequency_radps - 1e-9 || c.w[k] > config_.max_frequency_radps + 1e-9) {
          continue;
        }
        FilterRun r = evaluate(c);
        if (r.log_likelihood > best_run.log_likelihood) {
          best = c;
          best_run = r;
        }
      }
      for (double z : dampings) {
        if (z == best.zeta[k]) continue;
        ResonatorParams c = best;
        c.zeta[k] = z;
        FilterRun r = evaluate(c);
        if (r.log_likelihood > best_run.log_likelihood) {
          best = c;
          best_run = r;
        }
      }
    }
  };
  const bool search = !resonator_.valid || refits_since_search_ >= 7;
  if (search) {
    // Oscillators added one at a time over the grid, the others held; each kept while it raises
    // the likelihood. (The Bayesian information criterion, log n for two parameters, never kept a
    // second one on the simulator's seas; kept on a rise of the likelihood, the bench's rough
    // pitch error fell from 0.83 / 1.08 / 1.45 deg to 0.69 / 0.89 / 1.18 deg at 0.5 / 1 / 2 s:
    // docs/results.md.)
    for (int k = 0; k < config_.resonators; ++k) {
      ResonatorParams trial_best;
      FilterRun trial_run;
      for (double w : grid) {
        bool near = false;
        for (double o : best.w) near = near || std::abs(o - w) < 1.5 * step;
        if (near) continue;
        for (double z : dampings) {
          ResonatorParams c = best;
          c.w.push_back(w);
          c.zeta.push_back(z);
          FilterRun r = evaluate(c);
          if (r.log_likelihood > trial_run.log_likelihood) {
            trial_best = c;
            trial_run = r;
          }
        }
      }
      if (trial_best.w.empty()) break;
      if (k > 0 && trial_run.log_likelihood - best_run.log_likelihood < 0.0) break;
      best = trial_best;
      best_run = trial_run;
    }
    refits_since_search_ = 0;
  } else {
    best = {resonator_.omega_radps, resonator_.damping};
    best_run = evaluate(best);
    ++refits_since_search_;
  }
  if (best.w.empty() || !std::isfinite(best_run.log_likelihood)) {
    resonator_ = ResonatorModel{};
    return;
  }
  localPass();
  // The oscillators in frequency order (a stable layout for displays and tests).
  ResonatorModel m;
  m.valid = true;
  m.t_ref_s = bins.back().t_s;
  m.omega_radps = best.w;
  m.damping = best.zeta;
  m.variance.assign(best.w.size(), signal_var / static_cast<double>(best.w.size()));
  const Eigen::Index n = best_run.x.size();
  m.state.assign(best_run.x.data(), best_run.x.data() + n);
  m.covariance.resize(static_cast<std::size_t>(n * n));
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) m.covariance[static_cast<std::size_t>(i * n + j)] = best_run.P(i, j);
  }
  m.noise_var = noise_var;
  m.residual_rms = std::sqrt(best_run.innovation_ms);
  m.signal_rms = std::sqrt(bin_var);
  m.log_likelihood = best_run.log_likelihood;
  resonator_ = std::move(m);
  pushPending();
}

void DeckChannel::updateResonator(const Bin& bin) {
  ResonatorModel& m = resonator_;
  if (!m.valid) return;
  const Eigen::Index n = static_cast<Eigen::Index>(m.state.size());
  ResMat F, Q;
  transition({m.omega_radps, m.damping}, m.variance, config_.sample_period_s, &F, &Q);
  ResVec x = Eigen::Map<const ResVec>(m.state.data(), n);
  ResMat P = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      m.covariance.data(), n, n);
  filterBin(F, Q, std::lround((bin.t_s - m.t_ref_s) / config_.sample_period_s), bin.value(), bin.n,
            m.noise_var, &x, &P);
  m.t_ref_s = bin.t_s;
  for (Eigen::Index i = 0; i < n; ++i) {
    m.state[static_cast<std::size_t>(i)] = x[i];
    for (Eigen::Index j = 0; j < n; ++j) m.covariance[static_cast<std::size_t>(i * n + j)] = P(i, j);
  }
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
