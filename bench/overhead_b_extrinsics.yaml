# The second camera of bench/two_cameras.yaml: as calibration/overhead_extrinsics.yaml,
# 0.25 m further along arena x (still looking straight down).
camera_name: overhead_b
parent_frame: arena
child_frame: overhead_b_optical
translation: [2.5, 2.25, 3.0]    # m, optical centre in the arena frame
rotation: [1.0, 0.0, 0.0, 0.0]   # qx qy qz qw, arena <- optical (unit quaternion)
reprojection_rms_px: 0.0         # px; 0: a given pose, not calibrated
