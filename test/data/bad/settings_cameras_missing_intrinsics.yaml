# refused: every camera names its intrinsics file
cameras:
  - name: overhead
    extrinsics: ../../../calibration/overhead_extrinsics.yaml
