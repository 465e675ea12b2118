# refused: no such AprilTag family
detector:
  family: tag99h99
