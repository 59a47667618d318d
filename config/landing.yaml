# deckland guidance, landing state machine, missions and range filter parameters.
# Every key is optional (its default is the value written here); an unknown key is an error.
# Format of each comment: meaning, unit, accepted range. Defaults fit the paper's scenario:
# tags found from a 4 m maximum tracking altitude, a 70 cm pad, the motor cut under 0.10 m of
# relative height, 0.5 m peak-to-peak heave at 0.4-1.3 rad/s, an HC-SR04 at 30 Hz.
# "Altitude" below is the height of the quad's body origin above the deck.

range_filter:                    # eq. (2): constant-velocity Kalman filter on the ultrasonic range
  measurement_std_m: 0.02        # sqrt(R), 1-sigma noise of one reading; m; (0, 1]
  accel_std_mps2: 1.5            # sqrt(q), white relative acceleration of Q; m/s^2; (0, 50]
  initial_velocity_std_mps: 1.0  # velocity sigma at a (re)start; m/s; (0, 20]
  min_range_m: 0.02              # readings at or below are refused (HC-SR04 reads 0: no echo); m; [0, max_range_m)
  max_range_m: 4.0               # readings at or above are refused (HC-SR04 reads its max); m; (min_range_m, 20]
  gate_sigma: 4.0                # innovation gate, Mahalanobis distance; spikes beyond it refused; [1, 100]
  stale_timeout_s: 0.3           # no accepted reading for longer: stale (and not valid); s; (0, 10]
  reinit_gap_s: 1.0              # a reading after a longer gap restarts the filter at it; s; (0, 60]
  reinit_after_rejections: 5     # this many consecutive gate refusals that agree restart the filter (a real step); [2, 100]
  reinit_spread_m: 0.25          # "agree": their max - min is under this; m; (0, 5]
  min_updates_for_valid: 3       # accepted readings after a restart before the estimate is valid; [1, 100]
  tilt_correction: true          # with the attitude given, use range * cos(tilt) (the sensor looks along body z)
  max_tilt_rad: 0.6              # readings at a larger body tilt are refused (34 deg); rad; (0, 1.4]

horizontal:                      # eq. (3)-(4): p* = p_plat + Kp e + Ki int(e)
  kp: 0.3                        # proportional gain; dimensionless; [0, 5]
  ki_per_s: 0.5                  # integral gain; 1/s; [0, 5]
  max_correction_m: 1.0          # output limit on |Kp e + Ki int e|; m; (0, 10]
  max_integral_m: 0.5            # anti-windup clamp on |Ki int e|; m; [0, 10]
  max_setpoint_offset_m: 2.0     # limit on |p* - p_vehicle|; m; (0, 20]

gust_ff:                         # gust feed-forward: a Kalman filter on [v, d] per axis (thrust acceleration (g + a_z) z_b,xy / z_b,z in, velocity estimate measured), offset = -compliance * highpass(d)
  enabled: true                  # the default since session 8 (docs/results.md); false: the paper's setpoint, unchanged
  compliance_s2: 0.58            # the autopilot's steady position offset per m/s^2 of disturbance, 1 / (MPC_XY_P * MPC_XY_VEL_P_ACC) (PX4 defaults 0.95, 1.8); s^2; (0, 10]
  velocity_noise_mps: 0.05       # 1-sigma white noise of the velocity estimate per sample (measurement noise); m/s; (0, 5]
  disturbance_std_mps2: 0.5      # 1-sigma of the disturbance acceleration; m/s^2; (0, 20]
  disturbance_tau_s: 2.0         # its correlation time (Gauss-Markov); s; (0, 60]
  washout_tau_s: 3.0             # high-pass: a steady disturbance is left to the autopilot's velocity integrator; s; (0, 120]
  max_accel_mps2: 3.0            # the disturbance estimate clamped to this norm (contacts); m/s^2; (0, 20]
  max_offset_m: 0.4              # limit on |offset|; m; (0, 2]
  max_gap_s: 0.5                 # a longer gap between vehicle states restarts the observer; s; (0, 5]

pbvs:                            # PBVS look-and-move (landing.horizontal_law: pbvs)
  lambda_per_s: 1.0              # vpServo gain lambda; 1/s; (0, 10]
  lead_time_s: 1.3               # p* = p + v * lead_time (lambda * lead_time plays 1 + kp); s; (0, 10]
  max_speed_mps: 1.5             # limit of the horizontal task velocity; m/s; (0, 10]

vertical:                        # eq. (5)-(6), in compensation and landing
  descent_gain_per_s: 0.5        # v_desc(h) = -clamp(gain * h, min_descent, max_descent); 1/s; (0, 5]
  min_descent_mps: 0.15          # slowest commanded relative descent; m/s; (0, max_descent_mps]
  max_descent_mps: 0.5           # fastest commanded relative descent; m/s; (0, 3]
  kp_velocity: 1.0               # Kp of eq. (5) on e_vz = v_desc - v_rel; dimensionless; [0, 10]
  max_lead_m: 0.6                # eq. (6) integrated, p*_z += v*_z dt: the setpoint stays within this of the vehicle (anti-windup); m; (0, 5]
  max_down_speed_mps: 1.0        # limit of v*_z downwards; m/s; (0, 5]
  max_up_speed_mps: 1.5          # limit of v*_z upwards; m/s; (0, 5]
  max_accel_mps2: 2.0            # limit of the change of v*_z between steps (smooth entry, no jerks); m/s^2; (0, 20]

inspection:                      # circles of growing radius around the approximate pad position
  start_radius_m: 1.0            # radius of the first circle; m; [0, 50]
  radius_step_m: 1.5             # growth per revolution (keep under the camera footprint at max altitude); m; (0, 20]
  max_radius_m: 12.0             # beyond it the search starts again at start_radius_m; m; (start_radius_m, 200]
  speed_mps: 1.0                 # ground speed along the circles; m/s; (0, 10]

landing:                         # the state machine
  horizontal_law: pi             # pi (eq. (3)-(4), the paper's) or pbvs (vpServo look-and-move)
  max_tracking_altitude_m: 4.0   # initialization, ascending, inspection and give-up altitude; m; (min_tracking_altitude_m, 20]
  min_tracking_altitude_m: 1.0   # descending ends, compensation starts here; m; [0.3, max_tracking_altitude_m)
  altitude_tolerance_m: 0.15     # "at an altitude" within this; m; (0, 2]
  approx_deck_height_m: 0.5      # deck height in the world frame until the pad is seen; m; [-1000, 1000]
  deck_height_tau_s: 3.0         # low-pass time constant of the seen deck height (filters the heave out of altitudes); s; (0, 60]
  vertical_speed_mps: 0.5        # speed of the altitude waypoints (descending, ascending, holding); m/s; (0, 5]
  transit_speed_mps: 1.5         # initialization's flight to the approximate pad position; m/s; (0, 10]
  position_tolerance_m: 0.5      # initialization point reached within this horizontally; m; (0, 10]
  align_enter_m: 0.15            # aligned when the horizontal error is under this; m; (0, align_exit_m]
  align_exit_m: 0.30             # misaligned when over this (hysteresis); m; (0, 5]
  pad_timeout_s: 0.5             # a pad observation older than this is lost; s; (0, 10]
  ascend_timeout_s: 6.0          # ascending still without the pad after this: inspection; s; (0, 600]
  landing_height_m: 0.35         # compensation -> landing under this relative height (range); m; (cut_height_m, 2]
  cut_height_m: 0.10             # motor cut under this relative height (range); m; (0, 0.5]
  max_deck_roll_rad: 0.087       # deck roll limit for landing and touchdown (5 deg); rad; (0, 0.8]
  max_deck_pitch_rad: 0.087      # deck pitch limit for landing and touchdown (5 deg); rad; (0, 0.8]
  touchdown_align_m: 0.12        # horizontal error limit at the motor cut (70 cm pad); m; (0, 1]
  max_touchdown_speed_mps: 0.6   # |relative vertical speed| limit at the motor cut; m/s; (0, 3]
  abort_backoff_m: 0.5           # after an abort, hold at min_tracking_altitude_m + this; m; [0, 5]
  max_aborts: 3                  # aborts before giving up (hold at max_tracking_altitude_m for good); [1, 100]
  max_attempt_s: 45.0            # an attempt (compensation + landing, e.g. waiting for a level deck) longer than this aborts; s; (0, 600]
  landing_pad_timeout_s: 2.5     # in landing, the last pad observation counts this long (the camera is too close to see a tag in the last decimetres); s; [pad_timeout_s, 10]
  compensation_pad_timeout_s: 2.5 # in compensation, the pad unseen this long holds the height (reacquire_climb: climbs) over its last/predicted position before the abort (pad_timeout_s: the paper's immediate abort); s; [pad_timeout_s, landing_pad_timeout_s]
  range_timeout_s: 1.5           # in compensation and landing, the range unusable this long is held (no descent, no cut; the height from the deck's predicted heave or the pad seen) before the abort (0: the paper's immediate abort); s; [0, 5]
  reacquire_climb: true          # the pad unseen close to the deck: compensation climbs towards min_tracking_altitude_m, and landing not aligned for touchdown goes back to compensation (false: hold and wait blind); needs compensation_pad_timeout_s > pad_timeout_s
  misalign_timeout_s: 3.0        # in compensation and landing, a horizontal error over align_exit_m (a gust) up to this long without a break does not abort: no descent (landing goes back to compensation), the height held until within align_enter_m again; longer, the abort (0: the paper's immediate abort); s; [0, 30]
  control_period_max_s: 0.5      # a longer step is a gap: integrators reset, nothing integrated; s; (0, 5]
  touchdown_timing: calm_window  # when the final descent starts: calm_window (a predicted quiet moment of the deck, section calm_window; the default, docs/results.md) or immediate (the paper's)
  touchdown_confirmation: auto   # what confirms the touchdown before the motor cut: range (the paper's: range height under cut_height_m), multi_sensor (range, accelerometer spike and thrust fall agree, section touchdown), or auto (multi_sensor once an accelerometer and a thrust sample have both been received, range before)

mission:                         # takeoff, climb, cruise, descend tasks
  vertical_speed_mps: 1.0        # takeoff/climb/descend setpoint speed; m/s; (0, 5]
  altitude_tolerance_m: 0.2      # takeoff/climb/descend done within this of the height; m; (0, 2]
  position_tolerance_m: 0.3      # cruise done within this of the target; m; (0, 10]
  settle_speed_mps: 0.3          # and with the vehicle slower than this; m/s; (0, 5]

deck_predictor:                  # deck heave, roll, pitch over a sliding window: the heave as a mean + a few harmonics fitted by weighted least squares, roll and pitch by the resonator model
  sample_period_s: 0.1           # samples are averaged into bins this long; s; (0, 1]
  window_s: 40.0                 # fit window; s; [5, 600]
  min_window_s: 10.0             # data span needed before the first fit; s; [2, window_s]
  refit_period_s: 0.5            # time between refits; s; (0, 60]
  min_frequency_radps: 0.3       # lowest harmonic searched; rad/s; (0, max_frequency_radps)
  max_frequency_radps: 2.0       # highest harmonic searched; rad/s; (0, 20]
  frequency_step_radps: 0.01     # grid step of the frequency search; rad/s; (0, 1]
  harmonics: 6                   # harmonics fitted per signal; [1, 32]
  fit_weight_tau_s: 20.0         # a sample's weight in the fit is exp(-age / this); s; (0, 1e4]
  max_horizon_s: 6.0             # furthest prediction; s; [0.5, 60]
  max_gap_s: 5.0                 # a longer gap in a signal's samples restarts its model; s; (sample_period_s, 600]
  error_tau_s: 30.0              # memory of the scored prediction errors (the uncertainty); s; (0, 1e4]
  min_checks: 5                  # scored predictions at a horizon before the model is trusted there; [1, 10000]
  max_error_ratio: 0.7           # trusted when the scored RMS error is at most this times the signal's RMS; (0, 10]
  max_abs_heave_m: 1000.0        # deck heights beyond this are refused; m; (0, 1e5]
  max_abs_tilt_rad: 0.8          # deck roll or pitch beyond this is refused; rad; (0, 1.5]
  resonators: 2                  # resonator: damped oscillators driven by noise, tracked by a Kalman filter, at most this many; [1, 4]
  resonator_frequency_step_radps: 0.05  # resonator: frequency grid between min_ and max_frequency_radps; rad/s; (0, 0.5]
  resonator_min_damping: 0.03    # resonator: damping ratios searched, from this ...; [0.001, resonator_max_damping]
  resonator_max_damping: 0.15    # ... to this (three, geometric); [0.001, 0.9]

calm_window:                     # landing.touchdown_timing: calm_window; t* = argmin (v_deck/speed_scale)^2 + (tilt/tilt_scale)^2
  final_speed_mps: 0.135         # relative descent speed of the final approach (landing_height_m to the cut); m/s; (0, 1]
  search_s: 3.0                  # touchdown times searched beyond the earliest reachable; s; (0, 20]
  search_step_s: 0.1             # step of that search; s; (0, 1]
  speed_scale_mps: 0.2           # deck vertical speed that weighs as much as tilt_scale_rad; m/s; (0, 5]
  tilt_scale_rad: 0.025          # deck tilt that weighs as much as speed_scale_mps (1.4 deg); rad; (0, 1]
  refine_s: 0.5                  # the planned touchdown may move this much as predictions refresh; s; [0, 5]
  max_wait_s: 10.0               # longest wait at landing_height_m for the window, then the fall-back; s; (0, 120]
  deck_velocity_ff: true         # feed the predicted deck vertical velocity forward while waiting and descending
  ff_lead_s: 0.3                 # the velocity fed forward is the one predicted this far ahead (the autopilot's lag); s; [0, 2]
  confidence_wait_s: 120.0       # longest wait in landing for the heave to be predicted with confidence over the final approach, then the fall-back at once (max_wait_s still bounds the whole wait); s; [0, 120]
  measured_deck_velocity_ff: true   # without a confident prediction, feed forward the deck velocity measured (vehicle vz at the reading's time minus the range filter's relative velocity, eq. (2))
  measured_ff_max_age_s: 0.1     # ... only while that relative velocity is at most this old (uncompensated latency plus the time since the last reading; 0 with latency.compensation); s; [0, 1]
  tilt_without_confidence: true  # roll and pitch enter J wherever they are modelled, not only where predicted with confidence
  max_cost: 1.0                  # a window is taken only when J(t*) <= this, otherwise the search goes on (until max_wait_s); dimensionless; (0, 1e6]
  meet_at_planned_time: true     # the final approach's relative speed is (h - cut_height_m) / (t* - now), within [0.75, max_meet_speed_ratio] x final_speed_mps, so that it meets the deck at t*
  max_meet_speed_ratio: 1.0      # upper end of that speed, x final_speed_mps (1: only slower, never faster); [1, 2]
  approach_kp_velocity: 0.5      # Kp of eq. (5) on the relative velocity in the final approach and the shaped fall-back (vertical.kp_velocity elsewhere); dimensionless; [0, 10]
  best_window_after_wait: true   # after max_wait_s without a window, the best reachable touchdown time within search_s is taken whatever its J and confidence (the fall-back only if none is admissible then)
  relaxed_replans: 1             # a final approach taken so and interrupted (deck not level, not aligned) is planned again this many times (over the next search_s each) before the fall-back; [0, 10]
  level_at_touchdown: true       # a planned final approach goes on while the deck is predicted level at its touchdown time, though not level now (the motor cut still needs it level); false: level now, as the paper's descent
  recheck_at_start: true         # the final approach starts only while the refreshed J(t*) is still <= max_cost (else the plan is dropped and the search goes on until max_wait_s); false: a plan once made is flown
  start_with_pad_seen: true      # the final approach starts only while the pad is seen (landing.pad_timeout_s), not merely recent: blind, the horizontal error drifts with the state estimate; a plan waits for the pad until its touchdown time is missed (refine_s); false: started blind too
  wait_height_m: 0.25            # waiting for the window with the pad seen, the vehicle is brought down to this relative height and held there; the pad unseen, back up to landing_height_m: the centre tag seen larger measures the tilt better (rough.yaml: ~0.3 deg at 0.25 m, ~1 deg at 0.40 m) and the final approach is shorter, but gusts lose the pad sooner (the steadiness below keeps the vehicle up then; with it and wait_kp_velocity 0.5 safe on faults.yaml, docs/results.md "Session 22"; the default since session 24, "Session 24"); 0: off; m; 0 or (cut_height_m, landing_height_m)
  wait_height_max_error_m: 0.04  # wait_height_m only once the pad has been seen for wait_height_settle_s with the horizontal error within this (the small view low over the pad loses it in gusts); m; (0, 1]
  wait_height_settle_s: 1.0      # that long; s; [0, 10]
  wait_kp_velocity: 0.5          # Kp of eq. (5) on the relative velocity while waiting in landing for the window (vertical.kp_velocity before it; 1 oscillates over the deck low down); dimensionless; [0, 10]
  max_wait_confident_s: 15.0     # the wait for a window goes on to this long while the heave is predicted with confidence over the final approach (the search running, no J <= max_cost yet); max_wait_s ends it otherwise; at or below max_wait_s (0 too): off, max_wait_s for every wait; s; [0, 120]
  approach_recheck_until_s: 0.8  # during a planned final approach (not the relaxed one, not the fall-back), J(t*) is computed again at every step until this long before t*; above approach_max_cost the approach is broken off and the search goes on; 0: off; s; 0 or [0.2, 5]
  approach_max_cost: 2.0         # that limit of J; dimensionless; (0, 1e6]
  approach_retime_until_s: 0.3   # during a planned final approach, until this long before t*, t* moves to the least J the approach can still meet (speed within [0.75, max_meet_speed_ratio] x final_speed_mps) from the newest predictions; 0: off; s; 0 or [0.1, 5]

touchdown:                       # landing.touchdown_confirmation: multi_sensor; contact = accelerometer spike and thrust fall, agreeing with the range
  gravity_mps2: 9.81             # |g|; m/s^2; [9, 10.5]
  spike_mps2: 4.0                # | |specific force| - g | above this is a contact spike; m/s^2; (0, 100]
  spike_hold_s: 1.5              # a spike counts this long (the thrust falls after it); s; (0, 10]
  max_imu_age_s: 0.1             # newest accelerometer sample older than this: stale, no evidence; s; (0, 2]
  thrust_window_s: 0.3           # collective thrust (relative to hover) averaged over this; s; (0, 5]
  contact_thrust_ratio: 0.85     # mean thrust below this fraction of hover: the weight is on the deck; (0, 1]
  max_thrust_age_s: 0.2          # newest thrust sample older than this: stale, no evidence; s; (0, 2]
  range_agree_m: 0.25            # contact evidence agrees with a range height up to this (a sonar on the deck reads about its height above the feet); higher: disagreement, veto; m; (0, 2]
  confirm_timeout_s: 2.0         # range under cut_height_m without contact evidence for this long: veto; s; (0, 30]
  press_speed_mps: 0.5           # after a contact spike with the range at most press_max_height_m and the landing conditions holding, the final descent presses down at this speed relative to the deck until the thrust confirms the contact (or confirm_timeout_s vetoes it): a soft touchdown leaves the thrust near hover for a second or more; 0: off; m/s; 0 or (0, 2], at most landing.max_touchdown_speed_mps
  press_max_height_m: 0.15       # the range at most this for the press (the sonar on the deck reads about its height above the feet, plus its noise); m; (0, 0.5], at most range_agree_m

latency:                         # latency compensation of the range (docs/guidance.md, "Latency compensation")
  compensation: true             # bring the range estimate from its last reading to the control time with the vehicle's own motion: the filter tracks the deck's height in the world (false: the paper's relative filter predicted to now, which lags the vehicle's own acceleration; measured on every scenario, docs/results.md "Session 24")
  reorder_window_s: 0.3          # out-of-order readings this much older than the newest are re-ordered, older ones refused; s; [0, 2]
  max_forward_s: 0.5             # longest interval a range estimate is brought forward over; s; (0, 2]

state_estimate:                  # smoothing of the autopilot's position estimate (docs/guidance.md, "What the state estimate must be")
  position_tau_s: 0.5            # complementary filter: propagated with the estimate's velocity, pulled to its position with this time constant; 0: off; s; [0, 5]
  max_gap_s: 0.5                 # a longer gap between estimates restarts the filter; s; (0, 10]

pad_motion:                      # the pad's horizontal motion (constant-velocity Kalman filter): velocity feed-forward, intercept look-ahead, search centre
  enabled: true                  # guidance uses the estimate; false: the paper's law (eq. (3)-(4)) on the last observation and the search around the approximate pad
  accel_noise_mps2: 0.5          # white-acceleration noise of the pad's motion (turns, surge); m/s^2; (0, 20]
  min_pad_std_m: 0.02            # floor of an observation's 1-sigma (position_std_m); m; (0, 5]
  gps_noise_m: 1.0               # 1-sigma of the approximate pad (vessel GPS), for its velocity; m; (0, 50]
  gps_accel_noise_mps2: 0.2      # white-acceleration noise of the approximate pad's filter; m/s^2; (0, 20]
  initial_speed_std_mps: 3.0     # prior 1-sigma of the pad's velocity when no GPS velocity is known; m/s; (0, 50]
  gate_chi2: 16.0                # an observation further than this squared Mahalanobis distance is an outlier; (0, 1e4]
  max_outliers: 5                # outliers in a row before the track restarts at the new observation; [1, 1000]
  reset_gap_s: 5.0               # a longer gap between observations restarts the track; s; (0, 600]
  max_track_std_m: 1.5           # the track's prediction is the search centre while its 1-sigma is under this, then the approximate pad moved with its velocity; m; (0, 100]
  max_ff_speed_mps: 5.0          # limit of the horizontal velocity fed forward; m/s; (0, 20]
  turn_window_s: 3.0             # the pad's yaw observations over this give the turn rate (least-squares slope); s; [0.5, 30]
  min_turn_rate_dps: 0.5         # from this turn rate on, predictions beyond the last observation follow a coordinated turn (below: constant velocity); deg/s; [0, 30]
  search: predicted              # centre of the search for a lost pad (ascending, inspection): predicted (where the pad is now: the track's prediction, then the approximate pad moved with its velocity, fed forward) or last_seen (the paper's: ascending holds where the pad was lost, inspection circles the approximate pad's last fix); predicted or last_seen
