# refused: detector.decimation must be in [1, 8]
detector:
  family: tag36h11
  decimation: 0.0
