# A calm sea: little heave, roll and pitch; otherwise the paper's scenario.
sea:
  wind_speed_mps: 4.0
  heave_peak_to_peak_m: 0.1
  roll_amplitude_deg: 1.0
  pitch_amplitude_deg: 1.0
pad: ../pad.yaml
camera: ../camera.yaml
mission: ../land.mission
