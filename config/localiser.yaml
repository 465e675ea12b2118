# localiser_node settings (private parameters); the cameras come from a camera list such
# as config/sim_cameras.yaml. Every value is checked at start. All but detector.family and
# detector.max_hamming can be changed live: cfg/Localiser.cfg (README, "Live tuning").
detector:               # AprilTag 3 (apriltag_detector_t)
  family: tag36h11
  decimation: 1.0       # quad_decimate: full resolution (tracking windows make it cheap)
  blur: 0.0             # quad_sigma, px
  threads: 2            # nthreads of a whole-frame detection (the localiser's scan runs
                        # as tiles on the tracking threads)
  refine_edges: true
  max_hamming: 0        # corrected bits accepted
tracking:
  scan_sweep_frames: 6      # frames a sweep of the scan for lost and new tags takes (each
                            # frame scans `threads` tiles beside its windows)
  scan_min_contrast: 40     # grey levels: the scan skips parts of lower local contrast
  window_margin: 10.0       # px around each tag's predicted box (a window's cost grows
                            # with its area; 10 px covers the white border, one 4 px
                            # threshold tile and the prediction error)
  max_velocity_gap: 0.5     # s: constant-velocity prediction from views this close
  max_speed: 2.0            # m/s: faster apparent motion (a re-found tag) is not extrapolated
  threads: 2                # window detection threads
fusion:
  max_age: 0.05         # s: a view older than this no longer counts (views are not
                        # extrapolated: keep it about one frame period)
lost_after: 1.0         # s without a sighting before a robot is warned of
