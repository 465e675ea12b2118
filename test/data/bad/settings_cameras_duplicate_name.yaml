# refused: two cameras of one name would share topics and frames
cameras:
  - name: overhead
    intrinsics: ../../../calibration/overhead_intrinsics.yaml
    extrinsics: ../../../calibration/overhead_extrinsics.yaml
  - name: overhead
    intrinsics: ../../../calibration/overhead_intrinsics.yaml
    extrinsics: ../../../calibration/overhead_extrinsics.yaml
