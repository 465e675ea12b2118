machines:
  robot_pc_a: {user: lab}
robots:
  default: robot_pc_a
