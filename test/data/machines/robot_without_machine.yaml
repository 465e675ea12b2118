machines:
  robot_pc_a: {address: 192.0.2.21}
robots:
  1: robot_pc_a
