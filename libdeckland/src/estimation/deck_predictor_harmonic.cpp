// The deck predictor's harmonic model (deck_model: harmonic): its value and rate, and the
// channel's weighted least-squares fit of the sum of harmonics (DeckChannel::refit).
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "deckland/estimation/deck_predictor.h"

namespace deckland {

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

}  // namespace deckland
