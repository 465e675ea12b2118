# Loads (the loader's rules hold), but refused by the coordination check run by the planner
# and the tools (coordination_diagram.h): robots 1 and 2 swap places head-on along one line,
# so one would have to pass through the other.
name: head_on_swap
arena: {width: 4.0, height: 2.0}
limits: {s_min: 0.0, s_max: 0.2, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 10, d_safe: 0.3, eta_d: 3.0, n_conn: 1}
robots:
  - id: 1
    tag: {id: 0}
    waypoints: [[1.0, 1.0], [3.0, 1.0]]
  - id: 2
    tag: {id: 1}
    waypoints: [[3.0, 1.0], [1.0, 1.0]]
