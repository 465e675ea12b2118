# refused: transport is raw or compressed
cameras:
  - name: overhead
    intrinsics: ../../../calibration/overhead_intrinsics.yaml
    extrinsics: ../../../calibration/overhead_extrinsics.yaml
    transport: jpeg
