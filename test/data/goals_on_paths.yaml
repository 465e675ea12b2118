# Two robots whose goals lie on each other's paths. Robot 1 (first in right of way,
# 0.3 m/s) drives along y = 1.5 to its goal (4.5, 1.5); robot 2 (0.1 m/s) comes down
# x = 4.5 through that very point, round the bottom and up to its goal (1.5, 1.5) on robot
# 1's lane. Robot 1 gets to its goal in about 15 s, robot 2 is clear of it only after
# about 20 s: under the old resting rule (a robot gives way only to robots of higher
# priority) robot 1 parks at its goal in robot 2's way for good. Robot 2's goal is behind
# robot 1 by then. The pair's diagram is passable: robot 2 through first, then robot 1.
name: goals_on_paths
arena: {width: 6.0, height: 4.0}
limits: {s_min: 0.0, s_max: 0.3, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 10, d_safe: 0.3, eta_d: 5.0, n_conn: 1, order: [1, 2]}
robots:
  - id: 1
    tag: {id: 0}
    waypoints: [[0.5, 1.5], [2.5, 1.5], [4.5, 1.5]]
  - id: 2
    tag: {id: 1}
    limits: {s_max: 0.1}
    waypoints: [[4.5, 3.0], [4.5, 1.5], [4.4, 0.8], [3.9, 0.5], [2.1, 0.5], [1.6, 0.8], [1.5, 1.5]]
