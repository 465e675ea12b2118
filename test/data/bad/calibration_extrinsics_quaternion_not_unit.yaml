# refused: rotation quaternion not of unit norm
camera_name: overhead
parent_frame: arena
child_frame: overhead_optical
translation: [2.25, 2.25, 3.0]   # m, optical centre in the arena frame
rotation: [1.0, 0.0, 0.0, 0.01]   # qx qy qz qw, arena <- optical (unit quaternion)
reprojection_rms_px: 0.0         # px; 0: a given pose, not calibrated
