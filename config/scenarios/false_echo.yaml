# The paper's sea and mission with a false echo held under the sonar (the height check): from
# 0.5 s after the pilot enters compensation, every reading with an echo reads 1 m for 3 s (a rope
# or a tether under the sonar), its noise kept; `false_echo_from: deck` makes it the echo of an
# object 1 m above the deck. Range-only touchdown mode, what a robot without a thrust topic flies
# (landing.touchdown_confirmation: auto before the IMU and thrust arrive).
seed: 1
time_limit_s: 240
sea:
  wind_speed_mps: 7.0
  band_radps: [0.4, 1.3]
  heave_peak_to_peak_m: 0.5
  roll_amplitude_deg: 3.0
  pitch_amplitude_deg: 3.0
vessel:
  speed_mps: 0.0
  heading_deg: 0.0
  pad_start: [0.0, 0.0]
  deck_height_m: 0.5
pad: ../pad.yaml
camera: ../camera.yaml
camera_rate_hz: 30
rangefinder: {rate_hz: 30, noise_m: 0.01, min_m: 0.02, max_m: 4.0, spike_prob: 0.0, dropout_prob: 0.0}
faults:
  false_echo_m: 1.0
  false_echo_s: 3.0
  false_echo_from: fixed
  false_echo_state: compensation
  false_echo_delay_s: 0.5
landing_config:
  landing: {touchdown_confirmation: range}
quad:
  start: [-6.0, 4.0, 0.0]
mission: ../land.mission
