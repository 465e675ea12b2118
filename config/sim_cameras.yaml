# The testbed's cameras in simulation: sim_node renders them and localiser_node (and the
# offline localise_frames tool) read them; each takes this file's path as `cameras_file`.
# Relative paths are relative to this file's folder. One entry per camera:
#   name        topics /<name>/image_raw (and camera_info), frame <name>_optical
#   intrinsics  ROS camera_calibration YAML (plumb_bob)
#   extrinsics  the camera's pose in the arena (calibrate_arena writes it)
#   rate        frames per second (sim: rendered; localiser: expected, warned when slower)
#   transport   raw (sensor_msgs/Image) or compressed (sensor_msgs/CompressedImage)
cameras:
  - name: overhead
    intrinsics: ../calibration/overhead_intrinsics.yaml
    extrinsics: ../calibration/overhead_extrinsics.yaml
    rate: 15
    transport: raw
