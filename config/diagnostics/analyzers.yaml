# diagnostic_aggregator analyzers (launch/diagnostics.launch loads this into the
# aggregator's private namespace): every node's /diagnostics statuses grouped by what they
# are about, published on /diagnostics_agg as /<group>/<node> <status>. Status names are
# "<node name>: <status>" (diagnostic_updater's convention; README "Diagnostics" lists
# them). A status not updated for `timeout` s of ROS time turns STALE (so does a group
# that nothing matches: the localisation group is in localisation_analyzers.yaml, loaded
# only where a localiser runs); anything that matches no group is listed under /Other.
analyzers:
  robots:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Robots
    timeout: 5.0
    regex: '.*follower(_[0-9]+)?: .*'         # robot_<id>/follower (or follower_<id>)
  planner:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Planner
    timeout: 5.0
    regex: '(.*/)?planner: .*'               # planner, or robot_<id>/planner (distributed)
  safety:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Safety
    timeout: 5.0
    startswith: 'safety_monitor: '
  simulation:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Simulation
    timeout: 5.0
    regex: '(sim(_real|_virtual)?|run_monitor|robots/link_relay): .*'  # mixed.launch's sims too
