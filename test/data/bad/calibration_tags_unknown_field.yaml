# refused: unknown field
family: tag36h11
tags:
  - {id: 100, size: 0.12, x: 0.30, y: 0.30, z: 0.0, yaw: 0.0, height: 0.0}
  - {id: 101, size: 0.12, x: 4.20, y: 0.30, yaw: 0.0, height: 0.0}
  - {id: 102, size: 0.12, x: 4.20, y: 4.20, yaw: 0.0, height: 0.0}
  - {id: 103, size: 0.12, x: 0.30, y: 4.20, yaw: 0.0, height: 0.0}
  - {id: 104, size: 0.12, x: 2.25, y: 0.30, yaw: 1.5707963267948966, height: 0.0}
  - {id: 105, size: 0.12, x: 2.25, y: 4.20, yaw: -1.5707963267948966, height: 0.0}
  - {id: 106, size: 0.12, x: 2.25, y: 2.25, yaw: 3.141592653589793, height: 0.0}
  - {id: 107, size: 0.12, x: 1.20, y: 3.10, yaw: 0.5, height: 0.0}
