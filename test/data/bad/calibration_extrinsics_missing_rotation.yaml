# refused: rotation missing
camera_name: overhead
parent_frame: arena
child_frame: overhead_optical
translation: [2.25, 2.25, 3.0]   # m, optical centre in the arena frame
reprojection_rms_px: 0.0         # px; 0: a given pose, not calibrated
