# The visualisation group of the diagnostics aggregator (see analyzers.yaml), loaded with it
# by launch/diagnostics.launch where the visualiser runs (visualisation:=true).
analyzers:
  visualisation:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Visualisation
    timeout: 5.0
    startswith: 'visualiser: '
