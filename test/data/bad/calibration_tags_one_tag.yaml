# refused: one reference tag cannot fix a camera pose
family: tag36h11
tags:
  - {id: 100, size: 0.12, x: 0.30, y: 0.30, yaw: 0.0, height: 0.0}
