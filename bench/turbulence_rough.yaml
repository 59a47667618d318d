# The rough sea (config/scenarios/rough.yaml: 1.0 m of heave, 6 deg of roll and pitch) with its
# Ornstein-Uhlenbeck gusts (faults.gust_mps 0.5) replaced by the Dryden turbulence of a wind of
# 8 m/s at 20 ft (docs/simulation.md "Turbulence"): at the quad's 1-5 m, sigma_w = 0.8 m/s and
# sigma_u = sigma_v = 1.57 m/s (L_w = 3 m, L_u = 23 m). The mean wind at the quad stays none, as
# in rough.yaml, so the turbulence passes the quad at its own speed, at least 1 m/s.
sea:
  wind_speed_mps: 10.0
  band_radps: [0.4, 1.3]
  heave_peak_to_peak_m: 1.0
  roll_amplitude_deg: 6.0
  pitch_amplitude_deg: 6.0
vessel:
  deck_height_m: 0.8
faults:
  gust_mps: 0.0
turbulence:
  model: dryden
  wind_20ft_mps: 8.0
pad: ../config/pad.yaml
camera: ../config/camera.yaml
mission: ../config/land.mission
