# config/scenarios/five_robots.yaml as a mixed fleet (mixed_five_robots.test): robots 1
# and 2 are real (driven through the camera chain), 3, 4 and 5 virtual (simulated, no
# camera). Robot 5 crosses robot 1's path and robot 3 runs ahead of both, so the real
# robots must keep d_safe from and links to virtual ones.
name: mixed_five_robots
arena: {width: 4.5, height: 4.5}
limits: {s_min: 0.0, s_max: 0.15, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner:
  dt: 1.0
  horizon: 10
  d_safe: 0.4
  n_conn: 1
  order: [1, 2, 3, 4, 5]
  radio: {tx_power_dbm: -30.0, tx_gain_dbi: 0.0, rx_gain_dbi: 0.0, frequency_hz: 2.4e9,
          system_loss_db: 0.0, reference_distance_m: 1.0, path_loss_exponent: 3.5,
          shadowing_std_db: 6.0, temperature_k: 290.0, bandwidth_hz: 2.0e6,
          noise_figure_db: 10.0, snr_threshold_db: 10.0, outage_threshold: 0.05}
robots:
  - {id: 1, tag: {id: 0, size: 0.12, height: 0.15},
     waypoints: [[0.75, 0.5], [0.75, 1.2], [1.875, 2.25], [3.0, 3.3], [3.0, 4.0]]}
  - {id: 2, tag: {id: 1, size: 0.12, height: 0.15},
     waypoints: [[1.5, 0.5], [1.5, 1.2], [1.125, 2.25], [0.75, 3.3], [0.75, 4.0]]}
  - {id: 3, virtual: true, tag: {id: 2, size: 0.12, height: 0.15}, limits: {s_max: 0.25},
     waypoints: [[2.25, 0.5], [2.25, 1.2], [2.7, 2.25], [2.25, 3.3], [2.25, 4.0]]}
  - {id: 4, virtual: true, tag: {id: 3, size: 0.12, height: 0.15},
     waypoints: [[3.0, 0.5], [3.0, 1.2], [3.375, 2.25], [3.75, 3.3], [3.75, 4.0]]}
  - {id: 5, virtual: true, tag: {id: 4, size: 0.12, height: 0.15},
     waypoints: [[3.75, 0.5], [3.75, 1.2], [2.625, 2.25], [1.5, 3.3], [1.5, 4.0]]}
