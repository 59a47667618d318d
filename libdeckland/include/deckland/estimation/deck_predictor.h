#pragma once
/// \file
/// \brief Online prediction of the deck's heave, roll and pitch, 1-3 s (and more) ahead.
///
/// Beyond the paper. Each of the three signals is modelled over a sliding
/// window of its recent samples. The harmonic model (the heave's; roll and pitch use the resonator
/// model below): a mean plus a sum of a few harmonics:
///
///     y(t) ~ c + sum_k a_k cos(w_k t) + b_k sin(w_k t),   k = 1..harmonics
///
/// The frequencies w_k are found in the window by matching pursuit over a frequency grid
/// [min_frequency_radps, max_frequency_radps] (at each pass the frequency whose sinusoid removes
/// the most of the weighted residual, refined by a parabola through the grid's neighbours), and
/// c, a_k, b_k are then fitted jointly by weighted least squares (weights
/// exp(-age/fit_weight_tau_s), so the fit follows the sea's slowly beating envelope). The model is
/// refitted every refit_period_s and extrapolated to predict; its derivative gives the rates.
///
/// The other model (ResonatorModel, roll's and pitch's): the signal as a
/// mean plus the sum of `resonators` damped oscillators driven by white noise, seen through white
/// measurement noise, and tracked by a Kalman filter over the bins:
///
///     y_k'' + 2 zeta_k w_k y_k' + w_k^2 y_k = noise,   y = c + sum_k y_k + measurement noise
///
/// Each refit chooses (w_k, zeta_k) by the filter's likelihood over the window (a grid of
/// resonator_frequency_step_radps in [min_frequency_radps, max_frequency_radps] and three
/// dampings from resonator_min_damping to resonator_max_damping, a resonator added at a time and
/// kept while it raises the likelihood), the oscillators' variances from the signal's
/// variance less the measurement noise's (the spread of the samples within a bin). Between refits
/// every bin updates the filter. A prediction propagates the filtered state (each oscillator's free
/// decay) and its covariance. What it gains over the harmonic model: the present state is filtered
/// from all the window's samples under a model of the noise, and the amplitude and phase follow
/// the sea's beating (docs/results.md). It is the roll and pitch channels' model; the heave stays
/// harmonic (its samples are far less noisy for their size, and
/// the harmonics extrapolate them better).
///
/// Uncertainty: every refit records the model's predictions at the horizons 0.5, 1.0, ...,
/// max_horizon_s; when the samples at those times arrive the errors are scored into an
/// exponentially weighted mean square per horizon (error_tau_s). The 1-sigma of a prediction at
/// horizon h is the larger of the fit's residual RMS and the scored RMS at h (interpolated).
/// A channel is confident at h when at least min_checks predictions at h have been scored and
/// their RMS is at most max_error_ratio times the signal's own RMS about its mean.
///
/// Inputs (what the on-board chain has): the deck height in the world (vehicle altitude minus the
/// range filter's relative height, eq. (2), or the pad's height from padInWorld), the deck roll
/// and pitch of padInWorld. Samples are averaged into sample_period_s bins; gaps are allowed (the
/// fit uses the bins it has); a gap longer than max_gap_s restarts the channel. NaN, infinite,
/// out-of-range and out-of-order samples are refused (the call returns false).
///
/// \code
///   deckland::DeckPredictor predictor(deckland::DeckPredictorConfig{});
///   predictor.addHeave(t, vehicle_z - range.height_m);       // at the range rate
///   predictor.addTilt(obs.stamp_s, obs.deck_roll_rad, obs.deck_pitch_rad);  // per pad observation
///   const auto p = predictor.predict(deckland::DeckAxis::kHeave, t + 2.0);
///   if (p.valid && predictor.confident(deckland::DeckAxis::kHeave, 2.0)) use(p.value, p.rate,
///   p.std);
/// \endcode

#include <array>
#include <cstddef>
#include <deque>
#include <string>
#include <vector>

namespace deckland {

/// The predicted signals.
enum class DeckAxis {
  kHeave,  ///< deck height in the world, m
  kRoll,   ///< deck roll about the pad's x axis, rad
  kPitch,  ///< deck pitch about the pad's y axis, rad
};
constexpr std::size_t kDeckAxisCount = 3;
std::string toString(DeckAxis axis);

/// How a channel models its signal: the heave's is harmonic, roll's and pitch's resonator.
enum class DeckModel {
  kHarmonic,   ///< mean + a few harmonics fitted over the window, extrapolated (the file comment)
  kResonator,  ///< damped oscillators driven by noise, tracked by a Kalman filter (the file
               ///< comment)
};
std::string toString(DeckModel model);

/// Settings of the predictor (`deck_predictor:` in config/landing.yaml).
struct DeckPredictorConfig {
  double sample_period_s = 0.1;        ///< samples are averaged into bins this long, s, (0, 1]
  double window_s = 40.0;              ///< fit window, s, [5, 600]
  double min_window_s = 10.0;          ///< data span needed before a fit, s, [2, window_s]
  double refit_period_s = 0.5;         ///< time between refits, s, (0, 60]
  double min_frequency_radps = 0.3;    ///< lowest harmonic searched, rad/s, (0, max)
  double max_frequency_radps = 2.0;    ///< highest harmonic searched, rad/s, (min, 20]
  double frequency_step_radps = 0.01;  ///< grid step of the search, rad/s, (0, 1]
  int harmonics = 6;                   ///< harmonics fitted, [1, 32]
  double fit_weight_tau_s = 20.0;      ///< age at which a sample's weight falls to 1/e, s, (0, 1e4]
  double max_horizon_s = 6.0;          ///< furthest prediction, s, [0.5, 60]
  double max_gap_s = 5.0;        ///< a longer gap restarts the channel, s, (sample_period_s, 600]
  double error_tau_s = 30.0;     ///< memory of the scored prediction errors, s, (0, 1e4]
  int min_checks = 5;            ///< scored predictions at a horizon before confident, [1, 10000]
  double max_error_ratio = 0.7;  ///< confident when scored RMS <= this x signal RMS, (0, 10]
  double max_abs_heave_m = 1000.0;  ///< |deck height| beyond this is refused, m, (0, 1e5]
  double max_abs_tilt_rad = 0.8;    ///< |roll|, |pitch| beyond this is refused, rad, (0, 1.5]
  int resonators = 2;               ///< resonator: oscillators at most, [1, 4]
  double resonator_frequency_step_radps =
      0.05;                             ///< resonator: frequency grid step, rad/s, (0, 0.5]
  double resonator_min_damping = 0.03;  ///< resonator: lowest damping ratio searched, (0, max]
  double resonator_max_damping = 0.15;  ///< resonator: highest damping ratio searched, [min, 0.9]
  /// Throws InputError naming the first field out of its range.
  void validate() const;
};

/// One prediction of one signal at one time.
struct DeckPrediction {
  bool valid = false;      ///< a model exists and the time is within max_horizon_s of the data
  double t_s = 0.0;        ///< the time predicted, s
  double value = 0.0;      ///< m (heave) or rad (roll, pitch)
  double rate = 0.0;       ///< its time derivative, m/s or rad/s
  double std = 0.0;        ///< 1-sigma uncertainty of value (see the file comment)
  double horizon_s = 0.0;  ///< t_s minus the newest sample's time, s
};

/// The fitted model of one signal (for tests, docs and displays).
struct HarmonicModel {
  bool valid = false;
  double t_ref_s = 0.0;  ///< the model's time origin, s
  double mean = 0.0;
  std::vector<double> omega_radps, a, b;  ///< y = mean + sum a cos(w (t - t_ref)) + b sin(...)
  double residual_rms = 0.0;              ///< weighted RMS of the fit's residual
  double signal_rms = 0.0;                ///< weighted RMS of the samples about their mean
  double value(double t_s) const;
  double rate(double t_s) const;
};

/// The resonator model of one signal: the Kalman filter's state at t_ref_s, [y_1, y_1', ...,
/// y_K, y_K', c], and its covariance; predictions are the oscillators' free decay from it.
struct ResonatorModel {
  bool valid = false;
  double t_ref_s = 0.0;             ///< the newest bin filtered, s
  std::vector<double> omega_radps;  ///< undamped natural frequencies w_k, rad/s
  std::vector<double> damping;      ///< damping ratios zeta_k
  std::vector<double> variance;     ///< each oscillator's stationary variance of y_k
  std::vector<double> state;        ///< 2K + 1
  std::vector<double> covariance;   ///< (2K + 1)^2, row-major
  double noise_var = 0.0;           ///< one sample's measurement noise variance (within-bin spread)
  double residual_rms = 0.0;        ///< RMS of the filter's innovations over the window
  double signal_rms = 0.0;          ///< RMS of the samples about their mean
  double log_likelihood = 0.0;      ///< of the window's bins under the chosen parameters
  double value(double t_s) const;
  double rate(double t_s) const;
  /// 1-sigma of value(t_s): the state's covariance propagated, plus the noise driven since.
  double stddev(double t_s) const;
};

/// The predictor of one scalar signal (DeckPredictor holds three). Harmonic or resonator.
/// (HarmonicPredictor, its former name, is kept as a deprecated alias below.)
class DeckChannel {
 public:
  DeckChannel(const DeckPredictorConfig& config, double max_abs_value,
              DeckModel kind = DeckModel::kHarmonic);
  /// A sample at stamp_s; false (and nothing changes) when not finite, out of range, or older
  /// than the newest sample.
  bool add(double stamp_s, double value);
  DeckPrediction predict(double t_s) const;
  /// Scored RMS error at a horizon (interpolated between the scored horizons); NaN before any.
  double scoredRms(double horizon_s) const;
  /// Number of scored predictions at the scored horizon nearest at or above horizon_s.
  int checks(double horizon_s) const;
  bool confident(double horizon_s) const;
  /// The harmonic model (kHarmonic; invalid otherwise).
  const HarmonicModel& model() const { return model_; }
  /// The resonator model (kResonator; invalid otherwise).
  const ResonatorModel& resonatorModel() const { return resonator_; }
  DeckModel kind() const { return kind_; }
  /// Newest sample time, s (-inf before any).
  double lastStamp() const { return last_stamp_s_; }
  void reset();

 private:
  struct Bin {
    double t_s;
    double sum;
    int n;
    double sum_sq = 0.0;  ///< for the within-bin spread (the resonator's measurement noise)
    double value() const { return sum / n; }
  };
  struct Pending {
    double target_s;
    double value;
    std::size_t horizon_index;
  };
  void closeBin();
  void refit();
  void refitResonator();
  /// The newest bin into the resonator's filter (between refits).
  void updateResonator(const Bin& bin);
  bool modelValid() const;
  double modelValue(double t_s) const;
  double modelRate(double t_s) const;
  double signalRms() const;
  double residualRms() const;
  void pushPending();
  void score(double t_s, double value);
  std::size_t horizonIndex(double horizon_s) const;

  DeckPredictorConfig config_;
  double max_abs_value_;
  DeckModel kind_;
  std::vector<double> horizons_s_;  ///< 0.5, 1.0, ..., max_horizon_s
  std::deque<Bin> bins_;            ///< closed bins, oldest first
  bool open_ = false;
  Bin current_{0.0, 0.0, 0};
  double last_stamp_s_;
  double last_fit_s_;
  HarmonicModel model_;
  ResonatorModel resonator_;
  int refits_since_search_ = 0;  ///< resonator: refits since the last full search of the grid
  std::deque<Pending> pending_;
  std::vector<double> scored_ms_;
  std::vector<int> scored_n_;
};

/// The name of DeckChannel before it held other models than the harmonics.
using HarmonicPredictor [[deprecated("use deckland::DeckChannel")]] = DeckChannel;

/// Heave, roll and pitch of the deck (see the file comment).
class DeckPredictor {
 public:
  /// Throws InputError when the config does not validate.
  explicit DeckPredictor(const DeckPredictorConfig& config);
  /// Deck height in the world at stamp_s, m. False when refused.
  bool addHeave(double stamp_s, double deck_z_w_m);
  /// Deck roll and pitch at stamp_s, rad (padInWorld). False when refused (both or neither).
  bool addTilt(double stamp_s, double roll_rad, double pitch_rad);
  /// The signal at the absolute time t_s.
  DeckPrediction predict(DeckAxis axis, double t_s) const;
  /// The axis' model predicts horizon_s ahead within its error budget (file comment).
  bool confident(DeckAxis axis, double horizon_s) const;
  const DeckChannel& channel(DeckAxis axis) const {
    return channels_[static_cast<std::size_t>(axis)];
  }
  const DeckPredictorConfig& config() const { return config_; }
  void reset();

 private:
  DeckPredictorConfig config_;
  std::array<DeckChannel, kDeckAxisCount> channels_;
};

}  // namespace deckland
