# Stuck under the first right of way although the pair's diagram has a way through
# (robot 2 first).
# Robot 1 (first in right of way, 0.1 m/s) comes down x = 2.5 to its goal (2.5, 1.1), .1 m
# from robot 2's lane y = 1; robot 2 crawls along that lane at 0.02 m/s. Robot 1's goal
# would block robot 2 for good, so robot 1 gives way to it: it may not rest within the
# enforced distance D = sqrt(.3^2 + (.5 (.1 + .02))^2) + 1e-4 = .306 m of the lane until
# robot 2 is past x = 2.5 + sqrt(D^2 - .1^2) = 2.789. Robot 2 gives way to robot 1 (lower
# priority): it may not rest within D of robot 1's path, x in about [2.21, 2.79], until
# robot 1 has passed — reached its goal. Every plan ends at rest, and robot 2 covers at
# most 0.2 m in its 10-step horizon: it can never cross the 0.58 m stretch in one plan. So
# each waits for the other: the planner must detect it and resolve it (robot 2, stuck
# giving way by priority, is promoted above robot 1 and crosses first).
name: mutual_yield
arena: {width: 5.0, height: 3.5}
limits: {s_min: 0.0, s_max: 0.1, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 10, d_safe: 0.3, eta_d: 3.0, n_conn: 0, order: [1, 2]}
robots:
  - {id: 1, tag: {id: 0}, waypoints: [[2.5, 3.0], [2.5, 1.1]]}
  - {id: 2, tag: {id: 1}, limits: {s_max: 0.02}, waypoints: [[1.0, 1.0], [4.5, 1.0]]}
