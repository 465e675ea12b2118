# Five robots on crossing spline paths in a 4.5 m x 4.5 m arena, as in the seed's
# experiments. The reference for the scenario format: every field is shown, with units.
#
# Start and goal rows are 0.75 m apart so each robot begins and ends with >= 2 others
# within the ~2.07 m radio range (n_conn up to 2 is feasible); paths cross in the middle
# band, so d_safe binds; robot 3 is faster and would run ahead, so connectivity binds.
name: five_robots

arena:
  width: 4.5    # m, along x from the origin corner
  height: 4.5   # m, along y

limits:         # defaults for every robot; a robot may override any of them
  s_min: 0.0    # m/s (must be 0: robots must be able to stop)
  s_max: 0.15   # m/s
  a_min: -0.1   # m/s^2
  a_max: 0.1    # m/s^2
  omega_max: 1.0  # rad/s

planner:
  dt: 1.0       # s, receding-horizon step
  horizon: 10   # steps
  d_safe: 0.4   # m, no two robots closer than this
  n_conn: 1     # each robot keeps >= n_conn others within eta_d
  order: [1, 2, 3, 4, 5]   # decision order by robot id, or: random (with order_seed)
  # eta_d: 2.0  # m, give the range directly, or derive it from the radio model:
  radio:        # seed section 2.2.4; eta_d = robust range at outage <= outage_threshold
    tx_power_dbm: -30.0
    tx_gain_dbi: 0.0
    rx_gain_dbi: 0.0
    frequency_hz: 2.4e9
    system_loss_db: 0.0
    reference_distance_m: 1.0
    path_loss_exponent: 3.5
    shadowing_std_db: 6.0
    temperature_k: 290.0
    bandwidth_hz: 2.0e6
    noise_figure_db: 10.0
    snr_threshold_db: 10.0
    outage_threshold: 0.05

robots:
  # Each path leaves its start and enters its goal straight (0.7 m along y), so a robot
  # resting at a start or goal never blocks another's path; they cross in between.
  - id: 1
    tag: {id: 0, size: 0.12, height: 0.15, x: 0.0, y: 0.0, yaw: 0.0}  # m, m, m, m, rad
    waypoints: [[0.75, 0.5], [0.75, 1.2], [1.875, 2.25], [3.0, 3.3], [3.0, 4.0]]  # m, arena
    start_speed: 0.0   # m/s
  - id: 2
    tag: {id: 1, size: 0.12, height: 0.15}
    waypoints: [[1.5, 0.5], [1.5, 1.2], [1.125, 2.25], [0.75, 3.3], [0.75, 4.0]]
  - id: 3
    tag: {id: 2, size: 0.12, height: 0.15}
    limits: {s_max: 0.25}   # a faster robot
    waypoints: [[2.25, 0.5], [2.25, 1.2], [2.7, 2.25], [2.25, 3.3], [2.25, 4.0]]
  - id: 4
    tag: {id: 3, size: 0.12, height: 0.15}
    waypoints: [[3.0, 0.5], [3.0, 1.2], [3.375, 2.25], [3.75, 3.3], [3.75, 4.0]]
  - id: 5
    tag: {id: 4, size: 0.12, height: 0.15}
    waypoints: [[3.75, 0.5], [3.75, 1.2], [2.625, 2.25], [1.5, 3.3], [1.5, 4.0]]
