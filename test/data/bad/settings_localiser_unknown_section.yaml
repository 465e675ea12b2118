# refused: a misspelt section (detection for detector) must not silently mean the defaults
detection:
  family: tag36h11
lost_after: 1.0
