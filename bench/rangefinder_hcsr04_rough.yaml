# The rough sea (config/scenarios/rough.yaml: 1.0 m of heave, 6 deg of roll and pitch) with the
# rangefinder of a real HC-SR04, as bench/rangefinder_hcsr04.yaml gives it to the paper's sea.
sea:
  wind_speed_mps: 10.0
  band_radps: [0.4, 1.3]
  heave_peak_to_peak_m: 1.0
  roll_amplitude_deg: 6.0
  pitch_amplitude_deg: 6.0
vessel:
  deck_height_m: 0.8
faults:
  gust_mps: 0.5
pad: ../config/pad.yaml
camera: ../config/camera.yaml
mission: ../config/land.mission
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
