machines:
  robot_pc_a: {address: 192.0.2.21}
robots:
  default: robot_pc_a
  9: robot_pc_a
