#pragma once
/// \file
/// \brief Latency compensation: measurements applied at their capture time against buffered
/// vehicle states, and brought forward to the control time.
///
/// A rangefinder reading delivered `latency` seconds late measures the relative height at its
/// capture time t_c, not now. The paper's range filter (eq. (2)) tracks the relative height as
/// constant velocity: it lags whatever the vehicle itself does (it brakes and accelerates in the
/// final descent), and predicting it over the latency misses what the vehicle did meanwhile. Yet
/// the vehicle's motion is known from its own state estimate; only the deck's is not. So with
/// `compensation` the same filter (eq. (2), same gate and restarts) tracks the deck height in the
/// world, each reading applied at its capture time against the vehicle state then:
///
///     z_deck(t_c) = z_v(t_c) - h_meas(t_c)                       (the filter's measurement)
///     h(now)      = z_v(now) - z_deck(now),  z_deck(now) = z_deck(t_c) + vz_deck (now - t_c)
///     dh/dt(now)  = vz_v(now) - vz_deck
///
/// (z_v, vz_v: the vehicle's state estimate interpolated in a StateHistory; a bias of z_v cancels
/// in h.) Without compensation the filter tracks h itself and predicts it to now (the paper's).
///
/// Readings that arrive out of order (two drivers, a bus that reorders) are re-ordered:
/// CompensatedRangeFilter keeps the readings of the last `reorder_window_s` and the filter's state
/// before them; an older reading is inserted at its place and the filter replayed. A reading older
/// than the window is refused (kOutOfOrder) and counted, never silently dropped.
///
/// Where the relative height must cross a process boundary (the ROS range_filter and landing
/// nodes), the estimate at the capture time is sent with its stamp and bringForward() moves it to
/// the control time with the receiver's own state history: the same equations.
///
/// \code
///   deckland::StateHistory history(2.0);
///   deckland::CompensatedRangeFilter range(config.range_filter, config.latency);
///   history.add(state);                                   // at the autopilot's rate
///   const auto s = history.at(capture_stamp_s);
///   range.update(capture_stamp_s, range_m, s ? &*s : nullptr);
///   deckland::RangeEstimate e = range.estimate(now_s, history);  // at the control rate
/// \endcode

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <optional>

#include "deckland/estimation/missing_velocity.h"
#include "deckland/estimation/range_filter.h"
#include "deckland/types.h"

namespace deckland {

/// Parameters of the latency compensation (`latency:` of config/landing.yaml).
struct LatencyConfig {
  bool compensation =
      true;  ///< bring the range estimate to the control time with the vehicle's motion
  double reorder_window_s =
      0.3;  ///< out-of-order readings up to this much older are re-ordered, s, [0, 2]
  double max_forward_s = 0.5;  ///< longest interval an estimate is brought forward over, s, (0, 2]
  /// Throws InputError naming the first field out of its range.
  void validate() const;
};

/// Parameters of the state-estimate smoother (`state_estimate:` of config/landing.yaml).
struct StateSmootherConfig {
  double position_tau_s =
      0.5;  ///< complementary filter's time constant on the position, s, 0 (off) or (0, 5]
  double max_gap_s = 0.5;  ///< a longer gap between estimates restarts the filter, s, (0, 10]
  /// How long before its stamp each estimate describes the vehicle, s, [0, 0.1] (the longest a
  /// track's newest state is extrapolated over, VehicleTrack::at): an autopilot
  /// link without time synchronisation stamps the estimate when it arrives, its transport and
  /// the estimator's own lag late. VehicleTrack re-stamps each estimate this much earlier, so
  /// that a measurement is placed with the vehicle's state of its capture. 0: the stamps are the
  /// estimate's own time (MAVROS with time synchronisation).
  double stamp_delay_s = 0.0;
  /// Throws InputError naming the first field out of its range.
  void validate() const;
};

/// A complementary filter of the vehicle's position estimate: propagated with the estimate's own
/// velocity and pulled towards its position with time constant tau,
///     x~(k) = p + dt / (tau + dt) * (x(k) - p),   p = x~(k-1) + (v(k-1) + v(k)) / 2 * dt,
/// so that sample-to-sample white noise of the position (a GPS fix's scatter, a VIO's jitter) is
/// averaged over about tau while the motion itself passes through the velocity without lag; a
/// slow error of the estimate (a GPS bias) passes through unchanged, which is what the pad
/// observations and the autopilot share. Velocity and attitude are passed on as they come. The
/// pad observation, the horizontal error of eq. (3) and the setpoint all use the smoothed
/// position, so that it is one consistent frame.
///
/// Without a velocity there is nothing to propagate with: an estimate whose velocity was never
/// filled in (MissingVelocityCheck: exactly zero in three axes while the position moves over
/// 0.25 m) is passed on unchanged, as with tau 0, and velocityMissing() tells it, until a velocity
/// that is not exactly zero arrives (the filter then starts again at that estimate). Smoothed
/// with a zero velocity the position would lag the motion by its speed times tau.
class StateSmoother {
 public:
  explicit StateSmoother(const StateSmootherConfig& config = {});
  /// The smoothed state (the input unchanged when tau is 0, on the first call, after a gap or a
  /// stamp going backwards). A non-finite input is returned unchanged and does not enter the
  /// filter (StateHistory refuses it).
  VehicleState smooth(const VehicleState& estimate);
  /// Forget the filter (and the missing-velocity check): the next estimate is taken whole. Call
  /// it when the estimator itself was reset (an EKF reset, a change of origin: the position jumps
  /// within max_gap_s).
  void reset() {
    started_ = false;
    missing_velocity_.reset();
  }
  /// True while the estimates' velocity reads exactly zero although the position moves: the
  /// position is then passed on unsmoothed (see the class comment).
  bool velocityMissing() const { return missing_velocity_.missing(); }

 private:
  StateSmootherConfig config_;
  MissingVelocityCheck missing_velocity_;
  bool started_ = false;
  VehicleState last_;  ///< the last input
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
};

/// A short history of vehicle state estimates, to look up the state at a measurement's capture
/// time. Stamps must not go backwards.
class StateHistory {
 public:
  /// Keeps states no older than `span_s` before the newest (at least two).
  explicit StateHistory(double span_s = 2.0) : span_s_(span_s) {}
  /// False (and ignored) when not finite or older than the newest.
  bool add(const VehicleState& state);
  /// The state at t: interpolated (position and velocity linear, attitude slerp) inside the
  /// history; the oldest before it; the newest extrapolated with its velocity for at most 0.1 s
  /// after it. Nothing when empty.
  std::optional<VehicleState> at(double t) const;
  bool empty() const { return states_.empty(); }
  const VehicleState& newest() const { return states_.back(); }   ///< not when empty()
  const VehicleState& oldest() const { return states_.front(); }  ///< not when empty()
  std::size_t size() const { return states_.size(); }

 private:
  double span_s_;
  std::deque<VehicleState> states_;
};

/// A relative-height estimate made at its stamp t_c moved to now_s: the deck's height and rate
/// at t_c (its deck datum when given, else z_v(t_c) - h, vz_v(t_c) - dh/dt) carried forward at
/// that rate into the estimate's deck datum, and the relative height and rate against the
/// vehicle's state at now_s (equations in the file comment); the height variance grows by dt^2
/// times the velocity variance. Returned unchanged (stamp included, so that its age still shows)
/// when now_s is before t_c or more than max_forward_s after it, or an input is not finite.
RangeEstimate bringForward(const RangeEstimate& at_capture, const VehicleState& vehicle_at_capture,
                           const VehicleState& vehicle_now, double now_s, double max_forward_s);

/// Counters of the re-ordering and compensation (the filter's own are in filter().counters()).
struct CompensationCounters {
  std::uint64_t reordered = 0;  ///< out-of-order readings inserted at their place
  std::uint64_t too_late = 0;   ///< older than reorder_window_s (or a duplicate stamp): refused
  std::uint64_t no_state = 0;   ///< compensation on and no vehicle state at the capture: refused
};

/// The range filter of eq. (2) with out-of-order readings re-ordered and its estimate brought
/// forward to the control time (LatencyConfig). Used by LandingPipeline and the ROS nodes.
class CompensatedRangeFilter {
 public:
  /// Throws InputError when a config does not validate.
  CompensatedRangeFilter(const RangeFilterConfig& filter, const LatencyConfig& latency);

  /// One reading captured at stamp_s, raw range m; `at_capture` the vehicle state at stamp_s
  /// (its attitude: tilt correction and the tilt limit; its height: the deck height with
  /// compensation) or null. Returns why it was refused, if it was (kNoState: compensation on and
  /// no state; for a re-ordered reading: what the replay made of it).
  RangeReject update(double stamp_s, double range_m, const VehicleState* at_capture);

  /// The relative height and rate at t (the control time, or a capture time to be published):
  /// with compensation z_v(t) minus the deck height predicted to t, with the vehicle state at t
  /// from `history` (not valid without one), the deck height and rate themselves in the
  /// estimate's deck datum; without, the filter's own prediction to t (no deck datum).
  RangeEstimate estimate(double t, const StateHistory& history) const;

  void reset();
  const RangeFilter& filter() const { return filter_; }
  const CompensationCounters& counters() const { return counters_; }
  const LatencyConfig& config() const { return config_; }

 private:
  struct Reading {
    double stamp_s;
    double range_m;
    bool have_q;
    Eigen::Quaterniond q_wb;
    double offset_m;  ///< -z_v(stamp_s) with compensation, else 0
  };
  static RangeReject apply(RangeFilter& f, const Reading& r);

  LatencyConfig config_;
  RangeFilter filter_;  ///< base_ with the readings of window_ applied in stamp order
  RangeFilter base_;    ///< the filter before the readings of window_
  std::deque<Reading> window_;
  CompensationCounters counters_;
};

}  // namespace deckland
