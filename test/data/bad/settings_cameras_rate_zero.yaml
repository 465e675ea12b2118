# refused: rate must be in [0.1, 1000] frames per second
cameras:
  - name: overhead
    intrinsics: ../../../calibration/overhead_intrinsics.yaml
    extrinsics: ../../../calibration/overhead_extrinsics.yaml
    rate: 0
