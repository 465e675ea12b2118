# Reference tags fixed on the arena floor, for calibrate_arena (read by
# mvpc::localisation::loadArenaTags). Each tag's frame is floor_pose.h's: seen from above,
# printed face up, x from the bitmap's left column to its right, y from its bottom row to
# its top; yaw is that x axis from arena x. All fields are required.
#   family  AprilTag family the tags are printed from
#   tags    list, at least 2; per tag:
#     id      AprilTag id, unique; not a robot's tag id (scenarios use 0..N-1, N <= 100)
#     size    m, edge of the black square
#     x, y    m, tag centre in the arena frame
#     yaw     rad
#     height  m, tag plane above the floor (0: on the floor)
# Spread over the view (corners, edge middles, centre and one off the symmetry axes) so the
# camera pose is well determined.
family: tag36h11
tags:
  - {id: 100, size: 0.12, x: 0.30, y: 0.30, yaw: 0.0, height: 0.0}
  - {id: 101, size: 0.12, x: 4.20, y: 0.30, yaw: 0.0, height: 0.0}
  - {id: 102, size: 0.12, x: 4.20, y: 4.20, yaw: 0.0, height: 0.0}
  - {id: 103, size: 0.12, x: 0.30, y: 4.20, yaw: 0.0, height: 0.0}
  - {id: 104, size: 0.12, x: 2.25, y: 0.30, yaw: 1.5707963267948966, height: 0.0}
  - {id: 105, size: 0.12, x: 2.25, y: 4.20, yaw: -1.5707963267948966, height: 0.0}
  - {id: 106, size: 0.12, x: 2.25, y: 2.25, yaw: 3.141592653589793, height: 0.0}
  - {id: 107, size: 0.12, x: 1.20, y: 3.10, yaw: 0.5, height: 0.0}
