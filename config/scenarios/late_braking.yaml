# Robot 2 enters at full speed (0.3 m/s) 0.41 m from robot 1, on a lane that passes robot
# 1's start 0.32 m away. Checked once per step (safety_subsamples: 1), the planner keeps
# the curved-path safety distance sqrt((d_safe + e)^2 + ((s_1 + s_2) dt / 2)^2) = 0.388 m
# at the step instants (e = 0.046 m, docs/planner.md "Constraints over the whole step"),
# and within one step robot 2 cannot avoid coming closer: its first problem is infeasible,
# so it keeps its fallback (4.18: braking at a_min). The fallback still keeps d_safe, and
# robot 2 goes on once slow robot 1 has moved off.
name: late_braking

arena: {width: 4.0, height: 4.0}

limits: {s_min: 0.0, s_max: 0.3, a_min: -0.1, a_max: 0.1, omega_max: 1.0}

planner:
  dt: 1.0
  horizon: 10
  d_safe: 0.3
  eta_d: 3.0
  n_conn: 0
  order: [1, 2]
  safety_subsamples: 1  # at the default 2 (0.324 m) robot 1's first 5 mm make room

robots:
  - id: 1
    tag: {id: 0}
    limits: {s_max: 0.05, a_max: 0.01, a_min: -0.01}
    waypoints: [[2.0, 1.0], [2.0, 2.0]]
  - id: 2
    tag: {id: 1}
    start_speed: 0.3
    waypoints: [[1.75, 0.68], [3.5, 0.68]]
