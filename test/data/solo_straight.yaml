# One robot on a straight 2 m path (tests of plan_scenario's summary and JSON: no pair).
name: solo
arena: {width: 3.0, height: 3.0}
limits: {s_min: 0.0, s_max: 0.2, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 10, d_safe: 0.5, eta_d: 3.0, n_conn: 0, order: [1]}
robots:
  - {id: 1, tag: {id: 10}, waypoints: [[0.5, 1.5], [1.5, 1.5], [2.5, 1.5]]}
