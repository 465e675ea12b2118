# Malformed on purpose: virtual is not true or false.
name: three_robots
arena: {width: 4.0, height: 4.0}
limits: {s_min: 0.0, s_max: 0.2, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 8, d_safe: 0.4, eta_d: 1.5, n_conn: 1, order: [1, 2, 3]}
robots:
  - id: 1
    tag: {id: 0}
    waypoints: [[0.5, 0.5], [2.0, 3.5]]
  - id: 2
    tag: {id: 1}
    waypoints: [[1.5, 0.5], [1.0, 3.5]]
    virtual: simulated
  - id: 3
    tag: {id: 2}
    waypoints: [[2.5, 0.5], [3.0, 3.5]]
