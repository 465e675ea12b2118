# refused: fusion.max_age must be in [0.001, 10]
fusion:
  max_age: -0.05
