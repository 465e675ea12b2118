machines:
  robot_pc_a: {address: 192.0.2.21}
robots:
  default: robot_pc_a
  3: robot_pc_c
