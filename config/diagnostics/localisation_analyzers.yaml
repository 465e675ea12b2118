# The localisation group of the diagnostics aggregator (see analyzers.yaml), loaded with it
# by launch/diagnostics.launch where a localiser runs (localisation:=true).
analyzers:
  localisation:
    type: diagnostic_aggregator/AnalyzerGroup
    path: Localisation
    analyzers:
      cameras:
        type: diagnostic_aggregator/GenericAnalyzer
        path: Cameras
        timeout: 5.0
        contains: ': camera '                # localiser per camera, camera_node
      robots:
        type: diagnostic_aggregator/GenericAnalyzer
        path: Robots
        timeout: 5.0
        startswith: 'localiser: robot '
