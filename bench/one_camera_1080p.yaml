# bench/camera_latency's 1920x1080 case: the overhead camera of config/sim_cameras.yaml at
# 1920x1080 (overhead_1080p_intrinsics.yaml: the same view, 1.5 times the pixels).
# Format: config/sim_cameras.yaml. Relative paths are relative to this folder.
cameras:
  - name: overhead
    intrinsics: overhead_1080p_intrinsics.yaml
    extrinsics: ../calibration/overhead_extrinsics.yaml
    rate: 15
    transport: raw
