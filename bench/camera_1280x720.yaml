# The 640x480 camera of config/camera.yaml in a 1280x720 mode with the same horizontal field of
# view (62 deg, 37.5 deg vertically) and lens, for the per-frame budget of docs/perf.md.
image_width: 1280
image_height: 720
camera_name: picam_down_720p
camera_matrix:
  rows: 3
  cols: 3
  data: [1060.0, 0.0, 639.5, 0.0, 1060.0, 359.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.08, -0.12, 0.0004, -0.0003, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [1060.0, 0.0, 639.5, 0.0, 0.0, 1060.0, 359.5, 0.0, 0.0, 0.0, 1.0, 0.0]
