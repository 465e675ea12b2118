# Two robots whose straight paths cross at the arena centre at the same moment if both
# drive flat out: the safety distance must bind. Range given directly (no radio model).
name: two_robots_crossing

arena: {width: 3.0, height: 3.0}

limits: {s_min: 0.0, s_max: 0.2, a_min: -0.1, a_max: 0.1, omega_max: 1.0}

planner:
  dt: 1.0
  horizon: 10
  d_safe: 0.5
  eta_d: 3.0
  n_conn: 1
  order: [1, 2]

robots:
  - id: 1
    tag: {id: 10}
    waypoints: [[0.5, 0.5], [1.5, 1.5], [2.5, 2.5]]
  - id: 2
    tag: {id: 11}
    waypoints: [[2.5, 0.5], [1.5, 1.5], [0.5, 2.5]]
