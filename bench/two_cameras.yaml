# bench/camera_latency's second case: two synthetic cameras, both over the whole arena
# (the second 0.25 m along x from the first), so the localiser fuses two views of every
# robot. Format: config/sim_cameras.yaml. Relative paths are relative to this folder.
cameras:
  - name: overhead
    intrinsics: ../calibration/overhead_intrinsics.yaml
    extrinsics: ../calibration/overhead_extrinsics.yaml
    rate: 15
    transport: raw
  - name: overhead_b
    intrinsics: ../calibration/overhead_intrinsics.yaml
    extrinsics: overhead_b_extrinsics.yaml
    rate: 15
    transport: raw
