# refused: fps is not a field (rate is)
cameras:
  - name: overhead
    intrinsics: ../../../calibration/overhead_intrinsics.yaml
    extrinsics: ../../../calibration/overhead_extrinsics.yaml
    fps: 15
