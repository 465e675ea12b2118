# Four robots side by side in four lanes, driving in step along x (drop_*.test, the
# planner's drop tests). Lanes at y 1.0, 1.4, 2.1, 2.8: with eta_d 0.8 and n_conn 1 the
# links form the chain 1-2-3-4. Dropping robot 4 leaves every other robot a neighbour;
# dropping robot 3 leaves robot 4 with none (stranded). The grown disc of a dropped robot
# (d_safe 0.3 + s_max 0.15 x pose_timeout 0.5 + 0.15^2 / (2 x 0.1) = 0.4875 m) stays clear
# of the lanes 0.7 m beside it.
name: drop_four_lanes
arena: {width: 4.5, height: 4.5}
limits: {s_min: 0.0, s_max: 0.15, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 8, d_safe: 0.3, eta_d: 0.8, n_conn: 1, order: [1, 2, 3, 4]}
robots:
  - {id: 1, tag: {id: 0, size: 0.12, height: 0.15}, waypoints: [[0.75, 1.0], [3.75, 1.0]]}
  - {id: 2, tag: {id: 1, size: 0.12, height: 0.15}, waypoints: [[0.75, 1.4], [3.75, 1.4]]}
  - {id: 3, tag: {id: 2, size: 0.12, height: 0.15}, waypoints: [[0.75, 2.1], [3.75, 2.1]]}
  - {id: 4, tag: {id: 3, size: 0.12, height: 0.15}, waypoints: [[0.75, 2.8], [3.75, 2.8]]}
