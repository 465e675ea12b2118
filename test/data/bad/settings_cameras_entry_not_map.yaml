# refused: each camera is a map of fields
cameras:
  - overhead
