# The scenario a run uses, latched on /scenario by the planner (the centralised node, or in
# distributed mode the leader, the first robot of the priority order), so that a recording
# describes its own run: rmse_report reads it from the bag (launch/record.launch).
string name               # the scenario's name (its YAML `name`)
string source             # the file it was read from (or a label)
string text               # the whole YAML text of that file, as read
# m: the communication range in force, given in the file or derived from its radio model.
# A report uses this one: a range derived by another version of the radio model would differ.
float64 eta_d
# The planner node's settings as given: every private parameter set on the parameter server
# when it published this (the loader has refused unknown names and checked the values; a
# setting not listed is at its default, config/planner.yaml). key: the parameter's name in
# the node's namespace, e.g. "pose_timeout"; value: its value as JSON text, e.g. "0.5",
# "true", "\"centralised\"".
diagnostic_msgs/KeyValue[] settings
