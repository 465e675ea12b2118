# refused: a camera name becomes a topic and a frame: no '/'
cameras:
  - name: arena/overhead
    intrinsics: ../../../calibration/overhead_intrinsics.yaml
    extrinsics: ../../../calibration/overhead_extrinsics.yaml
