# A cyclic wait of three: robots on the sides of an equilateral triangle (side 2 m,
# vertices V1 (2.5, 3.655), V2 (1.5, 1.923), V3 (3.5, 1.923)). Robot i drives along the
# line V(i-1) -> V(i) to its goal V(i), so each robot's goal lies on the next robot's path
# (robot 1's V1 on robot 2's, 2's V2 on 3's, 3's V3 on 1's), which passes it on its way:
# each goal is a wait, for the next robot to pass. Robots 1 and 3 start 0.7 m before
# V(i-1), robot 2 3 m before V1. Fast robot 1 (0.3 m/s, first in right of way) is near V1
# after about 9 s; robot 2 (0.1 m/s) is past V1 only after about 38 s. Under the resting
# rule of priority alone robot 1 would park at V1, in robot 2's way, for good; giving way
# to robot 2 instead, it waits about 28 rounds — more than stuck_steps (20): a wait the
# planner must detect, report and see resolved. Every pair's diagram is passable.
name: cyclic_wait_three
arena: {width: 5.0, height: 7.0}
limits: {s_min: 0.0, s_max: 0.3, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 10, d_safe: 0.3, eta_d: 6.0, n_conn: 1, order: [1, 2, 3]}
robots:
  - id: 1
    tag: {id: 0}
    waypoints: [[3.85, 1.31613], [2.5, 3.65470]]
  - id: 2
    tag: {id: 1}
    limits: {s_max: 0.1}
    waypoints: [[4.0, 6.25278], [1.5, 1.92265]]
  - id: 3
    tag: {id: 2}
    limits: {s_max: 0.2}
    waypoints: [[0.8, 1.92265], [3.5, 1.92265]]
