# refused: a camera's key that is a map (found by fuzz_localisation_loaders)
cameras:
  - name: overhead
    intrinsics: ../../../calibration/overhead_intrinsics.yaml
    extrinsics: ../../../calibration/overhead_extrinsics.yaml
    ? {rate: 15}
    : 15
