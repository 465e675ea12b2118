# distributed_late_plan.test's scenario: three robots up parallel lanes at one speed, where
# connectivity hangs on one link. Robot 3's lane is 1.3 m from robot 1's and 1.9 m from
# robot 2's, with eta_d 1.5 m: robot 3 is in range of robot 1 only, and stays so only
# while the two are within 0.75 m of each other along y (sqrt(1.5^2 - 1.3^2)). In the
# order [2, 1, 3] robot 3 waits for robot 1's plans; when they are late it publishes its
# shifted plan (4.18) and comes to rest, while robots 2 and 1, which keep each other in
# range, plan on. Links that bound only the robot that planned last (one-sided) let robot
# 1 drive on and leave robot 3 alone; a link in force binds both ends, so robot 1 waits.
name: late_plan_three_lanes

arena: {width: 4.0, height: 4.5}

limits: {s_min: 0.0, s_max: 0.15, a_min: -0.1, a_max: 0.1, omega_max: 1.0}

planner:
  dt: 1.0
  horizon: 10
  d_safe: 0.4
  eta_d: 1.5
  n_conn: 1
  order: [2, 1, 3]

robots:
  - id: 1
    tag: {id: 0, size: 0.12, height: 0.15}
    waypoints: [[1.6, 0.5], [1.6, 4.0]]
  - id: 2
    tag: {id: 1, size: 0.12, height: 0.15}
    waypoints: [[1.0, 0.5], [1.0, 4.0]]
  - id: 3
    tag: {id: 2, size: 0.12, height: 0.15}
    waypoints: [[2.9, 0.5], [2.9, 4.0]]
