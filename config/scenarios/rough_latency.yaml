# rough.yaml (1.0 m of heave peak to peak, twice the paper's roll and pitch, stronger wind) with
# every camera frame and rangefinder reading delivered 150 ms after its capture
# (docs/results.md, "Latency compensation").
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
  latency_s: 0.15
pad: ../pad.yaml
camera: ../camera.yaml
mission: ../land.mission
