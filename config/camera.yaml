# A 640x480 downward camera like the paper's Raspberry Pi camera module (v2, 62.2 x 48.8 deg field
# of view), in the ROS camera_calibration format (what `rosrun camera_calibration cameracalibrator.py`
# writes). Replace it with your own calibration; the distortion model must be plumb_bob.
image_width: 640
image_height: 480
camera_name: picam_down
camera_matrix:
  rows: 3
  cols: 3
  data: [530.0, 0.0, 319.5, 0.0, 530.0, 239.5, 0.0, 0.0, 1.0]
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
  data: [530.0, 0.0, 319.5, 0.0, 0.0, 530.0, 239.5, 0.0, 0.0, 0.0, 1.0, 0.0]
