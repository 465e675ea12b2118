# calibration/overhead_intrinsics.yaml at 1920x1080 (bench/one_camera_1080p.yaml): the same
# view with 1.5 times the pixels, so fx = fy = 720 px and the centre at
# (1.5 (639.5 + 0.5) - 0.5, 1.5 (359.5 + 0.5) - 0.5); the distortion, on normalised
# coordinates, is unchanged.
image_width: 1920
image_height: 1080
camera_name: overhead
camera_matrix:
  rows: 3
  cols: 3
  data: [720.0, 0.0, 959.5, 0.0, 720.0, 539.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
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
  data: [720.0, 0.0, 959.5, 0.0, 0.0, 720.0, 539.5, 0.0, 0.0, 0.0, 1.0, 0.0]
