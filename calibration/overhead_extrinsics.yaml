# Pose of the overhead camera in the arena (format: include/mvpc_testbed/localisation/
# calibration.h; calibrate_arena writes this file for a real camera). This one is the
# simulator's: the optical centre 3 m above the arena centre, looking straight down, image
# x along arena x and image y along arena -y (rotation of pi about x: optical z = arena -z).
camera_name: overhead
parent_frame: arena
child_frame: overhead_optical
translation: [2.25, 2.25, 3.0]   # m, optical centre in the arena frame
rotation: [1.0, 0.0, 0.0, 0.0]   # qx qy qz qw, arena <- optical (unit quaternion)
reprojection_rms_px: 0.0         # px; 0: a given pose, not calibrated
