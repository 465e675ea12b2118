# refused: only plumb_bob is supported
image_width: 1280
image_height: 720
camera_name: overhead
camera_matrix:
  rows: 3
  cols: 3
  data: [480.0, 0.0, 639.5, 0.0, 480.0, 359.5, 0.0, 0.0, 1.0]
distortion_model: rational_polynomial
distortion_coefficients:   # k1 k2 p1 p2 k3
  rows: 1
  cols: 5
  data: [-0.03, 0.008, 0.0002, -0.0001, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [480.0, 0.0, 639.5, 0.0, 0.0, 480.0, 359.5, 0.0, 0.0, 0.0, 1.0, 0.0]
