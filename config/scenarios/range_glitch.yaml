# The paper's sea and mission with a range glitch near the deck (touchdown confirmation):
# the first time the sonar's true range falls under 0.45 m (the final descent), the echo
# of an object 0.3 m above the deck (a rope, a net) makes the readings 0.3 m short for 2 s, the
# shortfall ramped in over 1 s, slowly enough for the range filter to follow; and, as in
# faults.yaml, 5 % of the readings are spikes and 5 % have no echo (read 0).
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
rangefinder: {rate_hz: 30, noise_m: 0.01, min_m: 0.02, max_m: 4.0, spike_prob: 0.05, dropout_prob: 0.05, no_echo: zero}
faults:
  range_glitch_below_m: 0.45
  range_glitch_s: 2.0
  range_glitch_m: 0.3
  range_glitch_ramp_s: 1.0
quad:
  start: [-6.0, 4.0, 0.0]
mission: ../land.mission
