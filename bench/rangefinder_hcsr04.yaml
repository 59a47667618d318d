# The paper's simulated landing (config/scenarios/paper.yaml: same sea, vessel, sensors and
# mission) with the rangefinder of a real HC-SR04: no echo off a surface tilted more than 10 deg
# from the beam's rays, the 60 ms ping cycle, the time of flight, multipath at the deck's edge, and
# a per-run air temperature (20 +- 8 C) against the 20 C the sensor converts at.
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
pad: ../config/pad.yaml
camera: ../config/camera.yaml
camera_rate_hz: 30
rangefinder:
  rate_hz: 30
  noise_m: 0.01
  min_m: 0.02
  max_m: 4.0
  spike_prob: 0.0
  dropout_prob: 0.0
  max_incidence_deg: 10.0      # a flat deck tilted more than 17.5 deg (cone 15 deg) is not heard
  ping_period_s: 0.06          # the HC-SR04's 60 ms cycle: 30 Hz ticks read every other time
  time_of_flight: true         # the reading is the range when the ping met the deck
  multipath_prob: 0.3          # the beam across the deck's edge reads the farthest echo
  air_temperature_c: 20.0
  air_temperature_std_c: 8.0   # the air from run to run: +-1.4 % of range at 1 sigma
quad:
  start: [-6.0, 4.0, 0.0]
mission: ../config/land.mission
