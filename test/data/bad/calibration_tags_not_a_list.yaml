# refused: tags must be a list
family: tag36h11
tags: {id: 100, size: 0.12, x: 0.3, y: 0.3, yaw: 0.0, height: 0.0}
