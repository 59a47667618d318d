# deckland guidance, landing state machine, missions and range filter parameters.
# Every key is optional (its default is the value written here); an unknown key is an error.
# Each comment: meaning; unit; accepted range. Written from the tables of
# libdeckland/src/config/landing_tables.cpp (build/bin/deckland_config_reference --yaml).
# "Altitude" below is the height of the quad's body origin above the deck.

range_filter:                    # eq. (2): constant-velocity Kalman filter on the ultrasonic range
  measurement_std_m: 0.02        # sqrt(R), 1-sigma noise of one reading; m; (0, 1]
  accel_std_mps2: 1.5            # sqrt(q), white relative acceleration of Q; m/s^2; (0, 50]
  initial_velocity_std_mps: 1.0  # velocity 1-sigma at a (re)start; m/s; (0, 20]
  min_range_m: 0.02              # readings at or below are refused (an HC-SR04 reads 0 without an echo); m; [0, max_range_m)
  max_range_m: 4.0               # readings at or above are refused (an HC-SR04 reads its maximum); m; (min_range_m, 20]
  gate_sigma: 4.0                # innovation gate, Mahalanobis distance: spikes beyond it are refused; [1, 100]
  stale_timeout_s: 0.3           # no accepted reading for longer: stale (and not valid); s; (0, 10]
  reinit_gap_s: 1.0              # a reading after a longer gap restarts the filter at it; s; (0, 60]
  reinit_after_rejections: 5     # consecutive gate refusals that agree restart the filter (a real step); [2, 100]
  reinit_spread_m: 0.25          # they agree when their max - min is under this; m; (0, 5]
  min_updates_for_valid: 3       # accepted readings after a restart before the estimate is valid; [1, 100]
  tilt_correction: true          # with the attitude given, use range * cos(tilt) (the sensor looks along body z)
  max_tilt_rad: 0.6              # readings at a larger body tilt are refused; rad; (0, 1.4]

horizontal:                      # eq. (3)-(4): p* = p_plat + Kp e + Ki int(e)
  kp: 0.3                        # proportional gain; [0, 5]
  ki_per_s: 0.5                  # integral gain; 1/s; [0, 5]
  max_correction_m: 1.0          # output limit on |Kp e + Ki int e|; m; (0, 10]
  max_integral_m: 0.5            # anti-windup clamp on |Ki int e|; m; [0, 10]
  max_setpoint_offset_m: 2.0     # limit on |p* - p_vehicle|; m; (0, 20]

gust_ff:                         # gust feed-forward: the disturbance acceleration observed, high-passed, against the setpoint
  enabled: true                  # offset the setpoint against gusts; false: the paper's setpoint
  compliance_s2: 0.58            # the autopilot's steady position offset per m/s^2 of disturbance; s^2; (0, 10]
  velocity_noise_mps: 0.05       # 1-sigma white noise of the velocity estimate per sample; m/s; (0, 5]
  disturbance_std_mps2: 0.5      # 1-sigma of the disturbance acceleration; m/s^2; (0, 20]
  disturbance_tau_s: 2.0         # its correlation time (Gauss-Markov); s; (0, 60]
  washout_tau_s: 3.0             # high-pass time constant: a steady wind is left to the autopilot's integrator; s; (0, 120]
  max_accel_mps2: 3.0            # the disturbance estimate clamped to this norm (contacts); m/s^2; (0, 20]
  max_offset_m: 0.4              # limit on |offset|; m; (0, 2]
  max_gap_s: 0.5                 # a longer gap between vehicle states restarts the observer; s; (0, 5]

pbvs:                            # PBVS look-and-move with vpServo (landing.horizontal_law: pbvs)
  lambda_per_s: 1.0              # vpServo gain lambda; 1/s; (0, 10]
  lead_time_s: 1.3               # p* = p + v * lead_time; s; (0, 10]
  max_speed_mps: 1.5             # limit of the horizontal task velocity; m/s; (0, 10]

vertical:                        # eq. (5)-(6), in compensation and landing
  descent_gain_per_s: 0.5        # v_desc(h) = -clamp(gain * h, min_descent, max_descent); 1/s; (0, 5]
  min_descent_mps: 0.15          # slowest commanded relative descent; m/s; (0, max_descent_mps]
  max_descent_mps: 0.5           # fastest commanded relative descent; m/s; (0, 3]
  kp_velocity: 1.0               # Kp of eq. (5) on e_vz = v_desc - v_rel; [0, 10]
  max_lead_m: 0.6                # the integrated setpoint of eq. (6) stays within this of the vehicle; m; (0, 5]
  max_down_speed_mps: 1.0        # limit of v*_z downwards; m/s; (0, 5]
  max_up_speed_mps: 1.5          # limit of v*_z upwards; m/s; (0, 5]
  max_accel_mps2: 2.0            # limit of the change of v*_z between steps; m/s^2; (0, 20]

inspection:                      # circles of growing radius around the approximate pad position
  start_radius_m: 1.0            # radius of the first circle; m; [0, 50]
  radius_step_m: 1.5             # growth per revolution (under the camera footprint at max altitude); m; (0, 20]
  max_radius_m: 12.0             # beyond it the search starts again at start_radius_m; m; (start_radius_m, 200]
  speed_mps: 1.0                 # ground speed along the circles; m/s; (0, 10]

landing:                         # the state machine
  horizontal_law: pi             # horizontal tracking law: pi (eq. (3)-(4)) or pbvs (vpServo look-and-move); pi or pbvs
  max_tracking_altitude_m: 4.0   # initialization, ascending, inspection and give-up altitude; m; (min_tracking_altitude_m, 20]
  min_tracking_altitude_m: 1.0   # descending ends, compensation starts here; m; [0.3, max_tracking_altitude_m)
  altitude_tolerance_m: 0.15     # "at an altitude" within this; m; (0, 2]
  approx_deck_height_m: 0.5      # deck height in the world frame until the pad is seen; m; [-1000, 1000]
  deck_height_tau_s: 3.0         # low-pass time constant of the seen deck height; s; (0, 60]
  vertical_speed_mps: 0.5        # speed of the altitude waypoints (descending, ascending, holding); m/s; (0, 5]
  transit_speed_mps: 1.5         # initialization's flight to the approximate pad position; m/s; (0, 10]
  position_tolerance_m: 0.5      # initialization point reached within this horizontally; m; (0, 10]
  align_enter_m: 0.15            # aligned when the horizontal error is under this; m; (0, align_exit_m]
  align_exit_m: 0.3              # misaligned when over this (hysteresis); m; (0, 5]
  pad_timeout_s: 0.5             # a pad observation older than this is lost; s; (0, 10]
  ascend_timeout_s: 6.0          # ascending still without the pad after this: inspection; s; (0, 600]
  landing_height_m: 0.35         # compensation -> landing under this relative height (range); m; (cut_height_m, 2]
  cut_height_m: 0.1              # motor cut under this relative height (range); m; (0, 0.5]
  max_deck_roll_rad: 0.087       # deck roll limit for landing and touchdown; rad; (0, 0.8]
  max_deck_pitch_rad: 0.087      # deck pitch limit for landing and touchdown; rad; (0, 0.8]
  touchdown_align_m: 0.12        # horizontal error limit at the motor cut; m; (0, 1]
  touchdown_pad_age_s: 1.5       # the final descent above the cut height needs the pad seen within this; s; (0, landing_pad_timeout_s]
  max_touchdown_speed_mps: 0.6   # |relative vertical speed| limit at the motor cut; m/s; (0, 3]
  abort_backoff_m: 0.5           # after an abort, hold at min_tracking_altitude_m + this; m; [0, 5]
  max_aborts: 3                  # aborts before giving up (hold at max_tracking_altitude_m for good); [1, 100]
  max_attempt_s: 45.0            # an attempt (compensation + landing) longer than this aborts; s; (0, 600]
  landing_pad_timeout_s: 2.5     # in landing, the last pad observation counts this long; s; [pad_timeout_s, 10]
  compensation_pad_timeout_s: 2.5 # in compensation, the pad unseen this long holds the height before the abort; s; [pad_timeout_s, landing_pad_timeout_s]
  range_timeout_s: 1.5           # in compensation and landing, the range unusable this long holds before the abort; s; [0, 5]
  reacquire_climb: true          # the pad unseen close to the deck: climb to see it again (needs compensation_pad_timeout_s > pad_timeout_s)
  misalign_timeout_s: 3.0        # misaligned this long holds (no descent) before the abort; s; [0, 30]
  control_period_max_s: 0.5      # a longer step is a gap: integrators reset, nothing integrated; s; (0, 5]
  touchdown_timing: calm_window  # when the final descent starts: immediate (the paper's) or calm_window; immediate or calm_window
  touchdown_confirmation: auto   # what confirms the touchdown before the motor cut (section touchdown); range, multi_sensor or auto

mission:                         # takeoff, climb, cruise, descend tasks
  vertical_speed_mps: 1.0        # takeoff/climb/descend setpoint speed; m/s; (0, 5]
  altitude_tolerance_m: 0.2      # takeoff/climb/descend done within this of the height; m; (0, 2]
  position_tolerance_m: 0.3      # cruise done within this of the target; m; (0, 10]
  settle_speed_mps: 0.3          # and with the vehicle slower than this; m/s; (0, 5]

deck_predictor:                  # deck heave (harmonic model), roll and pitch (resonator model) over a sliding window
  sample_period_s: 0.1           # samples are averaged into bins this long; s; (0, 1]
  window_s: 40.0                 # fit window; s; [5, 600]
  min_window_s: 10.0             # data span needed before the first fit; s; [2, window_s]
  refit_period_s: 0.5            # time between refits; s; (0, 60]
  min_frequency_radps: 0.3       # lowest frequency searched; rad/s; (0, max_frequency_radps)
  max_frequency_radps: 2.0       # highest frequency searched; rad/s; (0, 20]
  frequency_step_radps: 0.01     # grid step of the harmonic model's frequency search; rad/s; (0, 1]
  harmonics: 6                   # harmonics fitted to the heave; [1, 32]
  fit_weight_tau_s: 20.0         # a sample's weight in the fit is exp(-age / this); s; (0, 1e4]
  max_horizon_s: 6.0             # furthest prediction; s; [0.5, 60]
  max_gap_s: 5.0                 # a longer gap in a signal's samples restarts its model; s; (sample_period_s, 600]
  error_tau_s: 30.0              # memory of the scored prediction errors (the uncertainty); s; (0, 1e4]
  min_checks: 5                  # scored predictions at a horizon before the model is trusted there; [1, 10000]
  max_error_ratio: 0.7           # trusted when the scored RMS error is at most this times the signal's RMS; (0, 10]
  max_abs_heave_m: 1000.0        # deck heights beyond this are refused; m; (0, 1e5]
  max_abs_tilt_rad: 0.8          # deck roll or pitch beyond this is refused; rad; (0, 1.5]
  resonators: 2                  # damped oscillators of the resonator model, at most; [1, 4]
  resonator_frequency_step_radps: 0.05 # the resonator model's frequency grid step; rad/s; (0, 0.5]
  resonator_min_damping: 0.03    # lowest damping ratio searched; [0.001, resonator_max_damping]
  resonator_max_damping: 0.15    # highest damping ratio searched (three, geometric); [0.001, 0.9]

calm_window:                     # landing.touchdown_timing: calm_window; t* = argmin (v_deck/speed_scale)^2 + (tilt/tilt_scale)^2
  final_speed_mps: 0.135         # relative descent speed of the final approach; m/s; (0, 1]
  search_s: 3.0                  # touchdown times searched beyond the earliest reachable; s; (0, 20]
  search_step_s: 0.1             # step of that search; s; (0, 1]
  speed_scale_mps: 0.2           # deck vertical speed that weighs as much as tilt_scale_rad; m/s; (0, 5]
  tilt_scale_rad: 0.025          # deck tilt that weighs as much as speed_scale_mps; rad; (0, 1]
  refine_s: 0.5                  # the planned touchdown may move this much as predictions refresh; s; [0, 5]
  max_wait_s: 10.0               # longest wait for a window, then the fall-back; s; (0, 120]
  deck_velocity_ff: true         # feed the predicted deck vertical velocity forward while waiting and descending
  ff_lead_s: 0.3                 # the velocity fed forward is the one predicted this far ahead; s; [0, 2]
  confidence_wait_s: 120.0       # longest wait for the heave to be predicted with confidence, then the fall-back; s; [0, 120]
  measured_deck_velocity_ff: true # without a confident prediction, feed forward the deck velocity measured
  measured_ff_max_age_s: 0.1     # ... only while its relative velocity is at most this old; s; [0, 1]
  tilt_without_confidence: true  # roll and pitch enter J wherever modelled, not only where confident
  max_cost: 1.0                  # a window is taken only when J(t*) is at most this; (0, 1e6]
  meet_at_planned_time: true     # the final approach's speed is set so that it meets the deck at t*
  max_meet_speed_ratio: 1.0      # upper end of that speed, x final_speed_mps (the lower end is 0.75); [1, 2]
  approach_kp_velocity: 0.5      # Kp of eq. (5) in the final approach and the fall-back; [0, 10]
  best_window_after_wait: true   # after max_wait_s the best reachable touchdown time is taken, whatever its J
  relaxed_replans: 1             # times an interrupted relaxed approach is planned again before the fall-back; [0, 10]
  level_at_touchdown: true       # a planned approach goes on while the deck is predicted level at t*
  recheck_at_start: true         # the approach starts only while the refreshed J(t*) is within max_cost
  start_with_pad_seen: true      # the approach starts only while the pad is seen, not merely recent
  wait_height_m: 0.25            # wait at this relative height (between cut_height_m and landing_height_m) while the pad is seen steadily; m; 0 (off) or (0, 2]
  wait_height_max_error_m: 0.04  # "steadily": the horizontal error within this; m; (0, 1]
  wait_height_settle_s: 1.0      # ... for this long; s; [0, 10]
  wait_kp_velocity: 0.5          # Kp of eq. (5) while waiting for the window; [0, 10]
  max_wait_confident_s: 15.0     # longest wait while the heave is predicted with confidence (at or below max_wait_s: off); s; [0, 120]
  approach_recheck_until_s: 0.8  # J(t*) is rechecked in the approach until this long before t*; s; 0 (off) or [0.2, 5]
  approach_max_cost: 2.0         # above this rechecked J the approach is broken off; (0, 1e6]
  approach_retime_until_s: 0.3   # t* moves to the least J in the approach's reach until this long before it; s; 0 (off) or [0.1, 5]

touchdown:                       # landing.touchdown_confirmation: multi_sensor; contact = accelerometer spike and thrust fall, agreeing with the range
  gravity_mps2: 9.81             # |g|; m/s^2; [9, 10.5]
  spike_mps2: 4.0                # | |specific force| - g | above this is a contact spike; m/s^2; (0, 100]
  spike_hold_s: 1.5              # a spike counts this long; s; (0, 10]
  max_imu_age_s: 0.1             # newest accelerometer sample older than this: stale, no evidence; s; (0, 2]
  thrust_window_s: 0.3           # collective thrust (relative to hover) averaged over this; s; (0, 5]
  contact_thrust_ratio: 0.85     # mean thrust below this fraction of hover: the weight is on the deck; (0, 1]
  max_thrust_age_s: 0.2          # newest thrust sample older than this: stale, no evidence; s; (0, 2]
  range_agree_m: 0.25            # contact evidence agrees with a range height up to this; higher: veto; m; (0, 2]
  confirm_timeout_s: 2.0         # range under cut_height_m without contact evidence this long: veto; s; (0, 30]
  press_speed_mps: 0.5           # after a contact spike, press down at this speed relative to the deck (at most landing.max_touchdown_speed_mps); m/s; 0 (off) or (0, 2]
  press_max_height_m: 0.15       # the range at most this for the press (at most range_agree_m); m; (0, 0.5]

latency:                         # latency compensation of the range
  compensation: true             # bring the range estimate to the control time with the vehicle's own motion (false: the paper's relative filter)
  reorder_window_s: 0.3          # out-of-order readings this much older than the newest are re-ordered; s; [0, 2]
  max_forward_s: 0.5             # longest interval a range estimate is brought forward over; s; (0, 2]

state_estimate:                  # the autopilot's position estimate: its smoothing and the delay of its stamps
  position_tau_s: 0.5            # complementary filter's time constant on the position (0: off); s; [0, 5]
  max_gap_s: 0.5                 # a longer gap between estimates restarts the filter; s; (0, 10]
  stamp_delay_s: 0.0             # each estimate describes the vehicle this long before its stamp (stamped on arrival, without time synchronisation): re-stamped this much earlier; s; [0, 0.1]

pad_motion:                      # the pad's horizontal motion (constant-velocity Kalman filter): feed-forward, intercept, search centre
  enabled: true                  # guidance uses the estimate; false: the paper's law and search
  accel_noise_mps2: 0.5          # white-acceleration noise of the pad's motion; m/s^2; (0, 20]
  min_pad_std_m: 0.02            # floor of an observation's 1-sigma; m; (0, 5]
  gps_noise_m: 1.0               # 1-sigma of the approximate pad (vessel GPS); m; (0, 50]
  gps_accel_noise_mps2: 0.2      # white-acceleration noise of the approximate pad's filter; m/s^2; (0, 20]
  initial_speed_std_mps: 3.0     # prior 1-sigma of the pad's velocity when no GPS velocity is known; m/s; (0, 50]
  gate_chi2: 16.0                # an observation further than this squared Mahalanobis distance is an outlier; (0, 1e4]
  max_outliers: 5                # outliers in a row before the track restarts at the new observation; [1, 1000]
  reset_gap_s: 5.0               # a longer gap between observations restarts the track; s; (0, 600]
  max_track_std_m: 1.5           # the track's prediction is used while its 1-sigma is under this; m; (0, 100]
  max_ff_speed_mps: 5.0          # limit of the horizontal velocity fed forward; m/s; (0, 20]
  turn_window_s: 3.0             # the pad's yaw observations over this give the turn rate; s; [0.5, 30]
  min_turn_rate_dps: 0.5         # from this turn rate on, predictions follow a coordinated turn; deg/s; [0, 30]
  search: predicted              # centre of the search for a lost pad: predicted or last_seen (the paper's); predicted or last_seen

height_check:                    # the range's relative height against the camera's and the odometry's height above the pad: a disagreement vetoes the entry into landing and the motor cut
  enabled: true                  # the check on; false: the range alone (the paper)
  tolerance_m: 0.1               # largest disagreement of range and reference, before the deck's motion since the reference's capture is added; m; (0, 2]
  range_offset_m: 0.0            # what the range reads minus the body origin's height above the pad (a rangefinder below base_link: negative); m; [-1, 1]
  camera_max_age_s: 0.3          # a reliable camera estimate up to this old is a reference; s; (0, 5]
  pad_max_age_s: 2.5             # the pad's last observed height up to this old is the odometry's reference; s; (0, 10]
  max_deck_speed_mps: 1.0        # the deck's vertical speed at most: the allowance grows with the reference's age by this; m/s; [0, 10]
  heave_window_s: 20.0           # the span of the pad heights seen over this bounds that allowance (the heave seen); s; 0 (off) or [2, 120]
  agreement_hold_s: 1.0          # without a reference the last verdict stands this long; after it: veto; s; [0, 10]
