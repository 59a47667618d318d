# The paper's simulated landing pad: 70 cm x 70 cm, four large tags in a square and one small tag
# at the centre (Fig. 1; tag 4 in the centre as in the paper's eq. (1)). Format: docs/architecture.md.
#
# Sizes (edge of the outer black square) are chosen for the Raspberry Pi camera of
# config/camera.yaml (640x480, fx = fy = 530 px, 62 x 49 deg field of view), see docs/perception.md:
#  - a 0.20 m tag is 530 * 0.20 / 4.0 = 26.5 px wide at the maximum tracking altitude (4 m above
#    the pad), above the ~25 px that tag36h11 needs at detector decimation 2;
#  - the 0.10 m centre tag, 0.125 m wide with its white border, still fits the 0.18 m x 0.24 m view
#    the camera has 0.2 m above the pad, i.e. when the landing gear is about to touch.
# With their white borders (10/8 of the black edge for tag36h11) no tag covers another.
family: tag36h11
size: [0.70, 0.70]           # pad extent, metres (x towards the bow, y to port)
tags:
  - {id: 0, size: 0.20, position: [ 0.21,  0.21, 0.0]}
  - {id: 1, size: 0.20, position: [-0.21,  0.21, 0.0]}
  - {id: 2, size: 0.20, position: [-0.21, -0.21, 0.0]}
  - {id: 3, size: 0.20, position: [ 0.21, -0.21, 0.0]}
  - {id: 4, size: 0.10, position: [ 0.00,  0.00, 0.0]}
