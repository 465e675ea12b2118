# Intrinsics of the testbed's overhead camera, in the ROS camera_calibration format (what
# `rosrun camera_calibration cameracalibrator.py` writes; read by
# mvpc::localisation::loadIntrinsics). Pixel centres at integer coordinates (OpenCV/ROS).
# A 1280x720 camera 3 m above a 4.5 m x 4.5 m arena: fx = fy = 480 px gives 160 px per
# metre on the floor (1 px ~ 6 mm) and a 4.5 m view across the 720 rows; mild barrel
# distortion. Replace with the real camera's calibration.
image_width: 1280
image_height: 720
camera_name: overhead
camera_matrix:
  rows: 3
  cols: 3
  data: [480.0, 0.0, 639.5, 0.0, 480.0, 359.5, 0.0, 0.0, 1.0]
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
  data: [480.0, 0.0, 639.5, 0.0, 0.0, 480.0, 359.5, 0.0, 0.0, 0.0, 1.0, 0.0]
